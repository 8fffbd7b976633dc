version: 0.1.0
commit: fcb369862f1908419ecff358db111830c3a061ca
study: studies/water_isotropic_rfc.yaml
study_hash: fnv1a64:8913687aef1e1d3f
profile: null
command:
- /tmp/h/bf2
- run
- studies/water_isotropic_rfc.yaml
- --jobs
- '1'
- --out
- /tmp/paper/wir_t04
