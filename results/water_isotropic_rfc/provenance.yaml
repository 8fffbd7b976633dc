version: 0.1.0
commit: 02164ca32b4853f8f042c5338b01d97dfc86b18c
study: studies/water_isotropic_rfc.yaml
study_hash: fnv1a64:8f5d0e04dbf43a60
profile: null
command:
- /tmp/bf_fix
- run
- studies/water_isotropic_rfc.yaml
- --jobs
- '2'
- --out
- /tmp/paper/wir_fix
