import numpy as np, sys
sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
from linloop import *
np.set_printoptions(precision=3)
for name,kw in [("base DOB",{}),("no DOB",dict(dob="none")),("DOB, mrac",dict(law="mrac")),("DOB dfmrac",dict(law="dfmrac")),
                ("noDOB mrac",dict(dob="none",law="mrac")),("noDOB dfmrac",dict(dob="none",law="dfmrac"))]:
    L=Loop(**kw)
    print(name, "rho=%.6f"%L.stable(), "c=",c_coef(L), "noise rms e(1nm)=%.3g nm"%(L.noise_rms(1e-9)*1e9), "e_true %.3g"%(L.noise_rms(1e-9,out='e_true')*1e9))
