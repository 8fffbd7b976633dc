version: 0.1.0
commit: 28504493a38c63fb78b1c77ef3038ec785a0473e
study: studies/verify_terzaghi.yaml
study_hash: fnv1a64:2633fae48c971887
profile: null
command:
- /tmp/bf-final
- run
- studies/verify_terzaghi.yaml
- --out
- /tmp/cmp2/verify_terzaghi
