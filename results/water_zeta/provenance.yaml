version: 0.1.0
commit: 6e0060a954b79ae38e74c05d0ea6f8d2f667ebc7
study: studies/water_zeta.yaml
study_hash: fnv1a64:7c77cf63f4f3ba60
profile: null
command:
- /tmp/h/bf30
- run
- studies/water_zeta.yaml
- --jobs
- '1'
- --out
- /tmp/paper/zeta
