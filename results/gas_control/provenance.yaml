version: 0.1.0
commit: 2ffcb685a4de71ea735dd6769f5c038f035bb2eb
study: studies/drafts/gas_control.yaml
study_hash: fnv1a64:21e17fe875b41f3f
profile: null
command:
- /tmp/bf_p
- run
- studies/drafts/gas_control.yaml
- --resume
- --only
- fracturing
- --jobs
- '1'
- --out
- /tmp/paper/gas_control
