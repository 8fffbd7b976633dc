version: 0.1.0
commit: 2ffcb685a4de71ea735dd6769f5c038f035bb2eb
study: studies/drafts/gas_initial_stress.yaml
study_hash: fnv1a64:df269f66456a78b5
profile: null
command:
- /tmp/bf_p
- run
- studies/drafts/gas_initial_stress.yaml
- --resume
- --only
- '4.8'
- --jobs
- '1'
- --out
- /tmp/paper/gis_all
