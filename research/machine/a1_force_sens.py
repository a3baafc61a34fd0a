"""Candidate-independent bound: how large a stage force (N) is needed, at each frequency,
to produce the machine's PI-SFC error (|E| = c w^2 A, c=1.4e-4, A=1 mm) in the validated loop?
Also: u, u_n, u_dob amplitude the loop would then show."""
import sys; sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import numpy as np
from linloop import Loop, FREQS9
np.set_printoptions(precision=3, linewidth=150)
c=1.4e-4; A=1e-3
for dob in ["classical","none"]:
  for law in [None,"mrac","dfmrac"]:
    L=Loop(dob=dob, law=law)
    fw=lambda w: np.array([0,0,0,0,1.0])
    ef=L.fresp(FREQS9, fw, "e")
    Ereq=c*(2*np.pi*FREQS9)**2*A
    F=Ereq/np.abs(ef)
    un=np.abs(L.fresp(FREQS9,fw,"u_n"))*F; ud=np.abs(L.fresp(FREQS9,fw,"u_dob"))*F; u=np.abs(L.fresp(FREQS9,fw,"u"))*F
    print(f"DOB={dob:9s} law={law}: |e/F| nm/N =",np.abs(ef)*1e9)
    print("    F needed (N):",F, "\n    |u_n|:",un,"\n    |u_dob|:",ud,"\n    |u|:",u)
