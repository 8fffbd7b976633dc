version: 0.1.0
commit: c6d54b9777416ca6cd5ddc296b2923f32ab7f8fe
study: studies/drafts/gas_boundary_stiffness.yaml
study_hash: fnv1a64:8f044802b9d4868e
profile: null
command:
- /tmp/bf_p
- run
- studies/drafts/gas_boundary_stiffness.yaml
- --resume
- --only
- infinite
- --jobs
- '1'
- --out
- /tmp/paper/gbs_inf
