"""H3: new controllers = Eq. 31 feed-forward with a position-channel slip dp (u/m) on K_f~[0]
(e.g. k1 = -c/g or c/g left out: dp = -+42.7).  Fit one dp to the new-MRAC and DFMRAC columns
of Table 9 (RMSE, 1 mm) in the linear twin; Table-10 plant, DOB, 1 nm-equivalent floor ignored."""
import sys; sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import numpy as np
from linloop import Loop, FREQS9
np.set_printoptions(precision=1, linewidth=170)
F=FREQS9; A=1e-3
mach_MR=np.array([21.74,57.67,105.01,167.68,244.84,334.07,449.70,574.45])
mach_DF=np.array([22.06,46.75,68.64,88.35,117.59,142.47,180.38,224.91])
def rms(law, dp, f=F, a=A):
    L=Loop(law=law); L.kf_tilde[0]+=dp; L._build()
    return np.abs(L.sine_error(f,a))/np.sqrt(2)*1e9
res=[]
for dp in np.arange(-60,61,2.0):
    m=rms('mrac',dp); d=rms('dfmrac',dp)
    err=np.sqrt(np.mean(np.log(np.r_[m/mach_MR, d/mach_DF])**2)); res.append((err,dp,m,d))
res.sort(key=lambda t:t[0])
for err,dp,m,d in res[:3]:
    print(f"dp={dp:+.0f}: rms-log-err {err:.3f}\n  MRAC {m}\n  mach {mach_MR}\n  DF   {d}\n  mach {mach_DF}")
# Table 5 (0.2 Hz, amplitudes) prediction with the best dp, new MRAC / DFMRAC
dp=res[0][1]
amps=np.array([5e-5,1e-4,5e-4,1e-3,5e-3])
t5_MR=np.array([1.70,1.68,7.39,20.00,128.99]); t5_DF=np.array([1.97,1.75,7.79,20.64,120.80])
m=np.array([rms('mrac',dp,[0.2],a)[0] for a in amps]); d=np.array([rms('dfmrac',dp,[0.2],a)[0] for a in amps])
fl=0.5
print("Table 5 held-out check (0.2 Hz, 50um..5mm), +0.5 nm floor:\n  MRAC", np.sqrt(m**2+fl**2), "\n  mach", t5_MR, "\n  DF  ", np.sqrt(d**2+fl**2), "\n  mach", t5_DF)
# Table 15 (0.1 Hz): 1 mm, 4 mm
for a,tm,td in [(1e-3,6.536,7.361),(4e-3,42.689,47.343)]:
    print(f"Table 15 {a*1e3:.0f} mm 0.1 Hz: MRAC {rms('mrac',dp,[0.1],a)[0]:.2f} (mach {tm}), DF {rms('dfmrac',dp,[0.1],a)[0]:.2f} (mach {td})")
print("--- separate fits")
for law,mach in [('mrac',mach_MR),('dfmrac',mach_DF)]:
    best=min(((np.sqrt(np.mean(np.log(rms(law,dp)/mach)**2)),dp) for dp in np.arange(-80,81,2.0)))
    print(law, "best dp=%+.0f rms-log-err %.3f"%(best[1],best[0]), rms(law,best[1]), mach)
