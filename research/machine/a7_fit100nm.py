"""Fit sigma0 (pre-sliding bristle stiffness, linear regime) to Table 7 PI-SFC for both signs of Delta_v."""
import sys; sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import numpy as np
from linloop import Loop, FREQS9
np.set_printoptions(precision=2, linewidth=170)
F=FREQS9; A=1e-7; floor=0.50
t7=np.array([0.67,0.69,1.22,1.13,1.57,2.17,2.97,3.73])
for dv in [280,-280]:
  best=None
  for s0 in np.arange(0,8.01e6,0.25e6):
    e=np.abs(Loop(dv_mis=dv, kx=s0).sine_error(F,A))/np.sqrt(2)*1e9
    m=np.sqrt(e**2+floor**2); err=np.sqrt(np.mean(np.log(m/t7)**2))
    if best is None or err<best[0]: best=(err,s0,m)
  print(f"Delta_v={dv}: best sigma0={best[1]:.3g} N/m, rms log err={best[0]:.3f}\n  model {best[2]}\n  T7    {t7}")
