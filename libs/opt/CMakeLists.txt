# Optimisation studies: the study file, in-process evaluations, the journal and the NLopt driver.
find_package(NLopt REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)  # each start's share of the threads (optimise.cpp)
set(gen ${CMAKE_CURRENT_BINARY_DIR}/generated)
fishkit_embed_text(FILE ${PROJECT_SOURCE_DIR}/schemas/study.schema.json VARIABLE fishkit_study_schema_text
                   HEADER ${gen}/study_schema_text.h)

add_library(fishkit_opt src/study.cpp src/evaluate.cpp src/journal.cpp src/optimise.cpp)
add_library(fishkit::opt ALIAS fishkit_opt)
target_include_directories(fishkit_opt PUBLIC include PRIVATE ${gen})
target_link_libraries(fishkit_opt PUBLIC fishkit::case fishkit::backend fishkit::post nlohmann_json::nlohmann_json
  PRIVATE fishkit::fsi fishkit::mbd NLopt::nlopt OpenMP::OpenMP_CXX)
