version: 0.1.0
commit: da11a39078203bbbd43b9482e6b64d68e408dcee
study: studies/water_anisotropic_rfc.yaml
study_hash: fnv1a64:47721699bbee157f
profile: null
command:
- /tmp/h/bf34
- run
- studies/water_anisotropic_rfc.yaml
- --jobs
- '1'
- --only
- 3-5
- --out
- /tmp/paper/warfc_3-5
