version: 0.1.0
commit: 435752c53232dd8bcb37b8cee0d3a3c7e9688ade
study: studies/drafts/gas_boundary_stiffness.yaml
study_hash: fnv1a64:c8ea565e679ec776
profile: ci
command:
- /tmp/bf_head
- run
- studies/drafts/gas_boundary_stiffness.yaml
- --profile
- ci
- --jobs
- '1'
- --out
- /tmp/ci_head/gas_boundary_stiffness
