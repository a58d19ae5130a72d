# shellcheck shell=bash
# The learned mode's pipeline (docs/recognition.md#held-out-sets; plain is the only one), sourced by scripts/run_experiments.sh.
# pipeline_options NAME: sets pipeline_segment, pipeline_learn and pipeline_recognize (the extra options of
# pcl_sq_segment, pcl_sq_learn_model and pcl_sq_recognize) and pipeline_model (the committed model in data/models that
# relearning gives); returns 1 for a NAME that is not plain.
# shellcheck disable=SC2034 # the variables are the callers'
pipeline_options() {
  case "$1" in
    plain) # the tools' defaults; the model learned with its up axis and P at the 5% quantile
      pipeline_segment="" pipeline_learn="-up_axis 1 -p_quantile 0.05" pipeline_recognize=""
      pipeline_model=figurine_segmented.json ;;
    *) return 1 ;;
  esac
}
