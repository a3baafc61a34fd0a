"""H2: the machine's PI-SFC / old-MRAC columns ran WITHOUT feed-forward (Eq. 12, 'standard PI-SFC'),
the new controllers with Eq. 31.  Ratios PI(no ff)/new(ff) in the linear twin, Table-10 plant, DOB,
1 mm, plus a position-channel mismatch dp (u/m) in the ff of the new controllers (their residual ~T r_dot)."""
import sys; sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import numpy as np
from linloop import Loop, FREQS9
np.set_printoptions(precision=3, linewidth=170)
F=FREQS9; A=1e-3
mach_PI=np.array([236.23,931.85,2114.25,3666.66,5681.70,8212.65,11199.14,14552.74])
mach_MR=np.array([21.74,57.67,105.01,167.68,244.84,334.07,449.70,574.45])
mach_DF=np.array([22.06,46.75,68.64,88.35,117.59,142.47,180.38,224.91])
rms=lambda L: np.abs(L.sine_error(F,A))/np.sqrt(2)*1e9
pi=rms(Loop(ff=False)); print("PI no ff   ", pi, "\nmachine PI ", mach_PI, "\nratio      ", mach_PI/pi)
for dp in [0.0, 26.0, 40.0]:
    L=Loop(law='mrac'); 
    mr=rms(Loop(law='mrac', dv_mis=0)) if dp==0 else None
    # position-channel mismatch in ff: add to kf_tilde[0]
    Lm=Loop(law='mrac'); Lm.kf_tilde[0]+=dp; Lm._build(); Ld=Loop(law='dfmrac'); Ld.kf_tilde[0]+=dp; Ld._build()
    m=rms(Lm); d=rms(Ld)
    print(f"dp={dp}: new MRAC rms {m}\n        DFMRAC rms  {d}\n        machine MR  {mach_MR}\n        machine DF  {mach_DF}")
    print("        PI(noff)/MRAC", pi/m, " PI(noff)/DF", pi/d)
