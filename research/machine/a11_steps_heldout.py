"""Held-out check on Table 18/19 (10 mm step, 1-5 mm/s) with the linear twin in the time domain:
baseline PI-SFC with Delta_v = 280 (fitted on Table 9), new controllers with Delta_p = -c/g (structural).
Reference = the package's jerk-limited multi-step (config table18_19); metrics over the whole run."""
import sys; sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
from pathlib import Path
import numpy as np
from scipy import signal
from npmdm_cli.experiment import build_runs
from npmdm_cli import simulation as S
from linloop import Loop, TS
raw, base, runs, name = build_runs(Path('/tmp/npmdm-c03422f/configs/table18_19_velocity_sweep.yaml'), [])
t19={'pi_sfc':[104.11,133.01,160.84,183.99,203.78,223.37,239.63,257.54],'dfmrac':[20.06,28.21,35.68,39.91,44.51,46.22,48.70,51.98],'new_mrac':[16.82,23.39,29.29,35.28,39.73,43.17,45.30,46.91]}
t18={'pi_sfc':[387.08,480.43,659.95,793.16,875.10,988.18,994.18,1158.93,1382.66],'dfmrac':[89.71,176.26,211.17,228.59,275.15,280.16,305.86,354.10,363.07],'new_mrac':[75.70,130.28,168.38,237.23,242.90,318.79,340.54,393.83,447.85]}
loops={'pi_sfc':Loop(dv_mis=280.0),'new_mrac':Loop(law='mrac'),'dfmrac':Loop(law='dfmrac')}
for k in ('new_mrac','dfmrac'):
    loops[k].kf_tilde[0]-=42.714; loops[k]._build()
seen=set(); i=0
for r in runs:
    v=r.scenario.reference.v_max_m_s
    if v in seen: continue
    seen.add(v)
    n=int(round(r.scenario.duration_s/TS)); t=np.arange(n)*TS
    rr,rd,rdd=S.reference_signals(r.scenario,t)
    w=np.column_stack([rr,rd,rdd,np.zeros(n),np.zeros(n)])
    line=f"v={v*1e3:.1f} mm/s:"
    for k,L in loops.items():
        sysd=(L.A,L.B,L.C[:1],L.D[:1],TS)
        _,y,_=signal.dlsim(sysd,w)
        e=y[:,0]; rms=np.sqrt(np.mean(e**2))*1e9; mx=np.max(np.abs(e))*1e9
        ref19=t19[k][i] if i<len(t19[k]) else float('nan')
        line+=f"  {k}: rms {rms:7.1f} (T19 {ref19:7.1f}) max {mx:7.1f} (T18 {t18[k][i]:7.1f})"
    print(line); i+=1
