"""Does the printed Appendix-A.1 P (P23 = -6.6931e8) or other PB variants give strong adaptation?"""
import sys; sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import numpy as np
from linloop import Loop
np.set_printoptions(precision=3, linewidth=160)
F=np.array([0.25,1.0,2.0]); A=1e-3
Pp=np.array([[193.0027,0.1599,-1.2445e4],[0.1599,0.0017,-6.6931e8],[-1.2445e4,-6.6931e8,1.1946e6]])
b=7/1.875
pbs={"computed":None,"printed P (P23=-6.69e8)":Pp[:,1]*b,"printed, P23=+6.69e-8":np.array([0.1599,0.0017,6.69e-8])*b}
for base in [dict(), dict(ff=False)]:
  for nm,pb in pbs.items():
    for law in [None,'mrac','dfmrac']:
        kw=dict(base); kw['law']=law
        if pb is not None: kw['pb']=pb
        L=Loop(**kw); rho=L.stable(); e=np.abs(L.sine_error(F,A))/np.sqrt(2)*1e9
        print(base, nm, law, "rho=%.6f"%rho, "rms nm", e)
