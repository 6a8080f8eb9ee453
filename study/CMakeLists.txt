# The study: every approximation of a scene against its ground truth, the error taken apart, the
# cheapest within budget, and the report.
add_library(iblab_study
  study.cpp study_cache.cpp study_command.cpp study_decomposition.cpp study_errors.cpp study_json.cpp
  study_recommendation.cpp study_reference.cpp study_sweeps.cpp study_variant_run.cpp study_variants.cpp)
target_link_libraries(iblab_study PUBLIC iblab_sweep iblab_farm iblab_fit iblab_compare)
# where study/study_report.py is found at run time
target_compile_definitions(iblab_study PRIVATE IBLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
