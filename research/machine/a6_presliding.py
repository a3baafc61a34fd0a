"""(d) small-amplitude excess: LuGre pre-sliding regime = bristle spring sigma0 (+ damper sigma1)
acting as a linear force for |x| << F_c/sigma0.  Table 7 (100 nm) PI-SFC vs model with
Delta_v = 280 (large-amplitude law) + sigma0 spring + 0.5 nm noise floor.
Also: Table 2 / Figure 60 numbers under Delta_v = 280."""
import sys; sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import numpy as np
from linloop import Loop, FREQS9
np.set_printoptions(precision=2, linewidth=170)
F=FREQS9; A=1e-7; floor=0.50
t7=np.array([0.67,0.69,1.22,1.13,1.57,2.17,2.97,3.73])
print("Table 7 PI-SFC :", t7)
for s0 in [0, 1e6, 2e6, 3e6, 5e6]:
  for s1 in [0.0]:
    L=Loop(dv_mis=280, kx=s0, fr_slope=s1)
    e=np.abs(L.sine_error(F,A))/np.sqrt(2)*1e9
    print(f"sigma0={s0:8.0e} rms(+{floor} floor) =", np.sqrt(e**2+floor**2), " rho=%.5f"%L.stable())
# same spring at 1 mm would be sliding (force bounded by F_c); linear value shown only as upper bound
print("--- Table 2 (thesis sim, no noise, 100 nm, 5 rad/s), DOB off and on, Delta_v=280:")
f2=5/(2*np.pi)
for dob in ['none','classical']:
  for law,g3 in [(None,0),('mrac',2e4),('mrac',1e6),('dfmrac',1e3)]:
    L=Loop(dv_mis=280, dob=dob, law=law, g3=g3) if law else Loop(dv_mis=280, dob=dob)
    e=abs(L.sine_error([f2],1e-7)[0])/np.sqrt(2)*1e9
    print(f"  DOB={dob:9s} law={law} g3={g3:g}: RMSE {e:.3f} nm")
print("--- Figure 60 guess (1 mm, 0.1 Hz), DFMRAC, DOB, Delta_v=280:",
      abs(Loop(dv_mis=280, law='dfmrac').sine_error([0.1],1e-3)[0])/np.sqrt(2)*1e9, "nm RMSE (thesis 7.33)")
