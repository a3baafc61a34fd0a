# ENSEMBLE, provisional: the two current machine models side by side, so that every
# predicted cell has a low and a high value (npmdm_cli/thesis/bands.py). The members were
# NOT chosen by cross-validation; that rule replaces this list once the cross-validated
# scores of the alternatives exist.
# Use: npmdm reproduce --model machine_ensemble (no --check: there is no committed objective).
name: machine_ensemble
status: ensemble
description: 'machine and machine_h3 side by side: the band low..high of their predictions'
members: [machine, machine_h3]
rule: 'provisional: the two current models (machine and its hypothesis H3), not yet chosen by
  cross-validation'
