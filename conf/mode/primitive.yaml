# The Reacher primitive (paper 3.2): the transparent task module drives a fresh learned output
# module, which is trained, then stored in <run_dir>/<store_dir>/ with the module store.
name: primitive
linear_gain: 3.0              # 1/s, transparent task module
angular_gain: 3.0             # 1/s
store_dir: modules
