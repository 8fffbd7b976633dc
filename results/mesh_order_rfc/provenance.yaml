version: 0.1.0
commit: 324066042512cc9c65e613aebdff3bb9a491ac6f
study: studies/drafts/mesh_order_rfc.yaml
study_hash: fnv1a64:f149c4e83d458035
profile: null
command:
- /work/paper/bf-3240660
- run
- studies/drafts/mesh_order_rfc.yaml
- --resume
- --only
- refine=1
- --jobs
- '1'
- --out
- /work/exp/s48/order
