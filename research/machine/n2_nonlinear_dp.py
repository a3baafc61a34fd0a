"""Nonlinear kernel check (Table-10 Stribeck friction k_atg=100, 1 nm noise, saturation, DOB)
of the velocity-channel mismatch: K_f~[0] += dp (spring term c/g left out) in the kernel's arguments (the reference
model keeps the design's B_mf). 1 mm sine, 1 Hz and 0.25 Hz, 4 s, metrics from 1.5 s."""
import sys, copy
from pathlib import Path
import numpy as np
from npmdm_cli.experiment import build_runs
from npmdm_cli import simulation as S
from npmdm_cli import kernel as K
raw, base, runs, name = build_runs(Path('/tmp/npmdm-c03422f/configs/table08_09_sine_frequency_1mm.yaml'),
        ['duration_s=4.0'])
for r in runs:
    f = r.scenario.reference.frequency_hz
    if f not in (0.25, 1.0, 2.0): continue
    ctrl = r.ctrl
    if r.controller not in ('new_mrac','dfmrac','mrac_un','dfmrac_un'): continue
    for dv in (0.0, -42.714):
        inp = S.prepare(r.scenario, ctrl, noise_seed=r.noise_seed)
        inp.args['kf_tilde'] = inp.args['kf_tilde'].copy(); inp.args['kf_tilde'][0] += dv
        out = S.run(inp, trace_every=10)
        n0 = int(1.5/1e-4); e = out.e[n0:]
        u = out.traces['u'][n0//10:]
        print(f"f={f} {r.controller:9s} dv={dv:5.0f}: RMSE {np.sqrt(np.mean(e**2))*1e9:9.2f} nm  max {np.max(np.abs(e))*1e9:9.2f} nm  |u|max {np.max(np.abs(u)):.3f} status {out.status}")
