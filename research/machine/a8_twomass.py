"""Second mass (structural mode) between actuated and measured body: stability and c."""
import sys; sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import numpy as np
from linloop import Loop
np.set_printoptions(precision=3, linewidth=170)
F=np.array([0.25,1,2.]); A=1e-3
for m2 in [0.1,0.5]:
  for k12 in [1e5,1e6,1e7,1e8]:
    for meas in [1,2]:
      L=Loop(two_mass=dict(m2=m2,k12=k12,d12=20.0,measure=meas))
      e=np.abs(L.sine_error(F,A)); f0=np.sqrt(k12*(1/m2+1/(1.7-m2)))/2/np.pi
      print(f"m2={m2} k12={k12:.0e} (mode {f0:6.0f} Hz) measured body {meas}: rho={L.stable():.4f}  c={e/(A*(2*np.pi*F)**2)}")
