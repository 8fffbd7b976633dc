version: 0.1.0
commit: 435752c53232dd8bcb37b8cee0d3a3c7e9688ade
study: studies/drafts/gas_initial_stress.yaml
study_hash: fnv1a64:e611dff864476030
profile: ci
command:
- /tmp/bf_head
- run
- studies/drafts/gas_initial_stress.yaml
- --profile
- ci
- --jobs
- '1'
- --out
- /tmp/ci_head/gas_initial_stress
