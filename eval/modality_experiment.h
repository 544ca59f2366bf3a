#ifndef SEMAP_EVAL_MODALITY_EXPERIMENT_H_
#define SEMAP_EVAL_MODALITY_EXPERIMENT_H_

#include <vector>

#include "eval/described_runs.h"
#include "eval/experiment_output.h"
#include "eval/recognition_experiments.h"

namespace semap::eval {

// (f) Table 5.5: what each descriptor type brings to graph-of-views recognition, on the
// approach runs described with the laser's TLD and size and the camera's surflet, TBGR
// and colour opponent. Per trial one set of dictionaries (Table 5.2's precise laser
// thresholds, the service's RGB-D ones) and one split (per object the run with the most
// views is the truth model); each rule keeps only some types' words: all five, one alone,
// all but one, and the laser's two (the models the live service had before the camera).
// Real precision counts a test nothing matched as wrong; apparent precision leaves it
// out. The black and the red armchair, one shape in two colours, are scored apart too.
ExperimentOutput ModalityExperiment(const std::vector<DescribedRun>& approach, const RecognitionOptions& options);

}  // namespace semap::eval

#endif  // SEMAP_EVAL_MODALITY_EXPERIMENT_H_
