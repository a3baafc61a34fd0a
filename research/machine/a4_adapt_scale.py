"""Velocity-channel mismatch Delta_v (u s/m) reproducing c; then how strong must s be
(pb -> lam*PB) for MRAC / DFMRAC to cut the error as on the machine?"""
import sys; sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import numpy as np
from linloop import Loop, FREQS9
np.set_printoptions(precision=3, linewidth=170)
A=1e-3; F=FREQS9
mach_PI=np.array([236.23,931.85,2114.25,3666.66,5681.70,8212.65,11199.14,14552.74])
mach_MR=np.array([21.74,57.67,105.01,167.68,244.84,334.07,449.70,574.45])
mach_DF=np.array([22.06,46.75,68.64,88.35,117.59,142.47,180.38,224.91])
print("machine PI/MRAC", mach_PI/mach_MR); print("machine PI/DF  ", mach_PI/mach_DF)
for dv in [-280.0, 280.0]:
    L=Loop(dv_mis=dv); e=np.abs(L.sine_error(F,A))/np.sqrt(2)*1e9
    print(f"dv_mis={dv}: PI rms nm", e, " c=", (e*np.sqrt(2)*1e-9/(A*(2*np.pi*F)**2))[[0,3,7]])
PB=Loop().des.PB
for dv in [-280.0]:
  e0=np.abs(Loop(dv_mis=dv).sine_error(F,A))
  for law in ['mrac','dfmrac']:
    for lam in [1,10,30,100,300,1000,3000,1e4]:
        L=Loop(dv_mis=dv, law=law, pb=lam*PB); rho=L.stable()
        e=np.abs(L.sine_error(F,A))
        print(f"{law:7s} lam={lam:7.0f} rho={rho:.6f} PI/ad=", e0/e)
