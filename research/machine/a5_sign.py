"""Sign-flipped / scaled adaptive channel with the velocity mismatch dv_mis=280."""
import sys; sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import numpy as np
from linloop import Loop, FREQS9
np.set_printoptions(precision=3, linewidth=170)
A=1e-3; F=FREQS9
PB=Loop().des.PB
e0=np.abs(Loop(dv_mis=280).sine_error(F,A))
for law in ['mrac','dfmrac']:
  for lam in [-1,-3,-10,-30,-100,-300,-1000]:
    L=Loop(dv_mis=280, law=law, pb=lam*PB); rho=L.stable()
    e=np.abs(L.sine_error(F,A))
    print(f"{law:7s} lam={lam:6.0f} rho={rho:.6f} PI/ad=", e0/e)
