version: 0.1.0
commit: 476a11ab953755e63412f67c2234492e36aa140d
study: studies/water_anisotropic_gfc.yaml
study_hash: fnv1a64:cf43f9507120e436
profile: null
command:
- /tmp/h/bf31
- run
- studies/water_anisotropic_gfc.yaml
- --jobs
- '1'
- --shard
- 0/2
- --out
- /tmp/paper/wagfc
