version: 0.1.0
commit: 2f7dc44e969d6977a03532a0461a742103537988
study: studies/drafts/gas_boundary_stiffness.yaml
study_hash: fnv1a64:ecaf7a46eff1b055
profile: ci
command:
- /tmp/bf
- run
- studies/drafts/gas_boundary_stiffness.yaml
- --profile
- ci
- --jobs
- '1'
- --out
- /tmp/ci/gas_boundary_stiffness
