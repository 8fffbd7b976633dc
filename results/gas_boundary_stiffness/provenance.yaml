version: 0.1.0
commit: 2f7dc44e969d6977a03532a0461a742103537988
study: studies/drafts/gas_boundary_stiffness.yaml
study_hash: fnv1a64:ecaf7a46eff1b055
profile: null
command:
- /work/paper/bf-2f7dc44
- run
- studies/drafts/gas_boundary_stiffness.yaml
- --jobs
- '1'
- --only
- stiffness=infGPa-m
- --out
- /work/paper/gbs-inf
