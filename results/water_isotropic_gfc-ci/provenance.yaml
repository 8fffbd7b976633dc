version: 0.1.0
commit: 05a809059f424318da6bff87527643f666854308
study: studies/water_isotropic_gfc.yaml
study_hash: fnv1a64:2cfb137222b2dc63
profile: ci
command:
- /tmp/bf-new
- run
- studies/water_isotropic_gfc.yaml
- --profile
- ci
- --jobs
- '2'
- --out
- /tmp/ci-new/water_isotropic_gfc
