version: 0.1.0
commit: 19a246f412f07d266fd87564ad3b49569109cc09
study: studies/drafts/gas_boundary_stiffness.yaml
study_hash: fnv1a64:ad900f442dcd661b
profile: ci
command:
- ./target/release/bentofrac
- run
- studies/drafts/gas_boundary_stiffness.yaml
- --profile
- ci
- --jobs
- '1'
- --out
- results/gas_boundary_stiffness-ci
