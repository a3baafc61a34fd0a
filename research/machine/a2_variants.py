"""Sweep of controller-implementation and plant variants in the validated linear loop.
Prints c = |E|/(A w^2) for PI-SFC at 0.25/1/2 Hz (1 mm) and the new-MRAC and DFMRAC RMSE ratios."""
import sys; sys.path.insert(0, __import__('os').path.dirname(__import__('os').path.abspath(__file__)))
import numpy as np
from linloop import Loop, FREQS9
from npmdm_cli.parameters import TABLE1, TABLE10
np.set_printoptions(precision=3, linewidth=160)
F=np.array([0.25,1.0,2.0]); A=1e-3
def row(name, **kw):
    out=[]
    for law in [None,'mrac','dfmrac']:
        try:
            L=Loop(law=law, **kw)
            rho=L.stable()
            e=np.abs(L.sine_error(F,A))
            out.append((rho,e))
        except Exception as ex:
            out.append((np.nan,np.full(3,np.nan)))
    (r0,e0),(r1,e1),(r2,e2)=out
    c=e0/(A*(2*np.pi*F)**2)
    print(f"{name:42s} rho={max(r0,r1,r2):.5f} c_PI={c} rmsPI nm={e0/np.sqrt(2)*1e9} PI/MRAC={e0/e1} PI/DF={e0/e2}")
machine_c = "machine: c_PI=[1.35e-4 1.32e-4 1.30e-4], rms=[236 3667 14553], PI/MRAC=[10.9 21.9 25.3], PI/DF=[10.7 41.5 64.7]"
print(machine_c)
row("baseline (table10 plant, table1 design, DOB)")
row("derivs=filter 1kHz", derivs="filter")
row("derivs=filter 159Hz (dv 159Hz)", derivs="filter", dv_cut_hz=159.15)
row("dv 159Hz analytic derivs", dv_cut_hz=159.15)
row("ff without r_ddot", ff_acc=False)
row("ff without r_dot", ff_vel=False)
row("no ff (Eq. 12)", ff=False)
row("DOB nominal table10", nominal_dob=TABLE10)
row("DOB nominal table10, km only", nominal_dob=TABLE10, dob_gain="km")
row("FF model table10", nominal_ff=TABLE10)
row("design+DOB+ff table10", nominal_design=TABLE10)
row("plant=table1 (perfect model)", plant=TABLE1)
row("DOB wc=100", wc=100.0)
row("DOB off", dob="none")
row("act delay 1", act_delay=1)
row("act delay 5", act_delay=5)
row("y delay 2", ydelay=2)
row("act lag 1 ms", act_tau=1e-3)
row("two-mass m2=0.5 k12=1e6 meas 2", two_mass=dict(m2=0.5,k12=1e6,d12=10))
row("two-mass m2=0.5 k12=1e5 meas 2", two_mass=dict(m2=0.5,k12=1e5,d12=10))
row("kx=+3000 N/m", kx=3000.0)
row("viscous x100 (d+100)", fr_slope=100.0)
