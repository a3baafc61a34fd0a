# The six fold fits of machine_cv (each fitted without one experiment group) as one
# ensemble: the spread of machine_cv's parameters across folds, not a spread of structures.
# Its `reproduce --model` coverage was not measured (six catalogues); the out-of-fold band of
# the cross-validated structures is in crossval_tol0.3.json (npmdm crossval).
# Use: npmdm reproduce --model research/calibrations/cv/machine_cv_folds.yaml --jobs 2
name: machine_cv_folds
status: ensemble
description: the six fold fits of machine_cv (LuGre, noise, dv on the baseline controllers)
members: [machine_cv/t45.yaml, machine_cv/t67.yaml, machine_cv/t89.yaml, machine_cv/t1415.yaml, machine_cv/t1617.yaml, machine_cv/t1819.yaml]
rule: parameter sets of one structure, the adopted machine's, one per cross-validation fold; not chosen by a score
