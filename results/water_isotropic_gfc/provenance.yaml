version: 0.1.0
commit: 41efc7075c8d2a5db4e98f97928f6e65067263e4
study: studies/water_isotropic_gfc.yaml
study_hash: fnv1a64:1096c90b8dbd8459
profile: null
command:
- /tmp/h/bf33
- run
- studies/water_isotropic_gfc.yaml
- --jobs
- '1'
- --resume
- --out
- /tmp/paper/wigfc
