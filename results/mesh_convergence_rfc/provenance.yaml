version: 0.1.0
commit: 4ff8dcd25cb88c7790bf90ad2d3eca3ef167e0f9
study: studies-4ff8dcd/mesh_convergence_rfc.yaml
study_hash: fnv1a64:74d85ce3c5e5bcfc
profile: null
command:
- ./bf-4ff8dcd
- run
- studies-4ff8dcd/mesh_convergence_rfc.yaml
- --jobs
- '1'
- --resume
- --out
- /work/paper/mcr
