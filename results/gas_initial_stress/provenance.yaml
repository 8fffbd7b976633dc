version: 0.1.0
commit: 8a8d18a745b4c8f95acc4cf1d654e700883db082
study: studies/drafts/gas_initial_stress.yaml
study_hash: fnv1a64:ba44fa8417771ad4
profile: null
command:
- /tmp/bf_run
- run
- studies/drafts/gas_initial_stress.yaml
- --jobs
- '1'
- --only
- sigma_v=5.8
- --out
- /tmp/paper/gis
