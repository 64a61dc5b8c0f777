# common/predict: the map predictor as a component: its dataset, thresholds, overlay, metrics, tuner and the
# Predictor facade the planners, the service and the tools use (docs/PREDICTOR.md).
add_library(surveyor_predict STATIC dataset.cpp evaluate.cpp metrics.cpp predicted_planner.cpp predictor.cpp prior_gain_planner.cpp synthesized_view.cpp probability_source.cpp threshold.cpp)
surveyor_target_defaults(surveyor_predict)
target_link_libraries(surveyor_predict PUBLIC surveyor_models surveyor_planning nlohmann_json::nlohmann_json
                                        PRIVATE fmt::fmt)
target_link_libraries(surveyor_common INTERFACE surveyor_predict)
