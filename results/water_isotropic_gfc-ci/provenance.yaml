version: 0.1.0
commit: 476a11ab953755e63412f67c2234492e36aa140d
study: studies/water_isotropic_gfc.yaml
study_hash: fnv1a64:3c1df92b2a1d8d28
profile: ci
command:
- /tmp/h/bf31
- run
- studies/water_isotropic_gfc.yaml
- --profile
- ci
- --jobs
- '1'
- --out
- /tmp/paper/wigfc_ci
