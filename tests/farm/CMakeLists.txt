# The farm tests (label farm): glint farm plans submitted to a one-node Slurm cluster
# (scripts/slurm-local.sh, Debian's slurm-wlm + munge, daemons run as root), verified and
# compared with a single-process bake. The cluster is a CTest fixture: started before the
# first farm test, stopped after the last one, also when a test fails; started with
# --watch parent, so that it stops too when ctest itself is killed. It takes free ports of
# its own and keeps its sockets in a short folder, so two test runs on one machine (two
# build trees), or a Slurm already running there, don't collide, whatever the build
# folder's path. The tests share it (RESOURCE_LOCK), one at a time.
set(GLINT_FARM_WORK "${CMAKE_CURRENT_BINARY_DIR}/work")
set(GLINT_FARM_SLURM_DIR "${CMAKE_CURRENT_BINARY_DIR}/slurm")
set(GLINT_FARM_ENV
  "GLINT=$<TARGET_FILE:glint>"
  "PRESETS=${GLINT_RESOURCE_BUILD_DIR}"
  "WORK=${GLINT_FARM_WORK}"
  "SLURM_CONF=${GLINT_FARM_SLURM_DIR}/slurm.conf"
  "GLINT_SLURM_DIR=${GLINT_FARM_SLURM_DIR}"
  "SLURM_LOCAL=${PROJECT_SOURCE_DIR}/scripts/slurm-local.sh")

add_test(NAME farm_cluster_start COMMAND bash "${PROJECT_SOURCE_DIR}/scripts/slurm-local.sh" start --watch parent)
add_test(NAME farm_cluster_stop COMMAND bash "${PROJECT_SOURCE_DIR}/scripts/slurm-local.sh" stop)
set_tests_properties(farm_cluster_start PROPERTIES FIXTURES_SETUP slurm LABELS farm ENVIRONMENT "${GLINT_FARM_ENV}"
                     RESOURCE_LOCK slurm)
set_tests_properties(farm_cluster_stop PROPERTIES FIXTURES_CLEANUP slurm LABELS farm ENVIRONMENT "${GLINT_FARM_ENV}"
                     RESOURCE_LOCK slurm)

foreach(t plan_checks verify_catches slurm_bake slurm_cancel slurm_kill_running slurm_render wait_stops two_clusters)
  add_test(NAME farm_${t} COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/farm_tests.sh" ${t})
  set_tests_properties(farm_${t} PROPERTIES FIXTURES_REQUIRED slurm LABELS farm RESOURCE_LOCK slurm
                       ENVIRONMENT "${GLINT_FARM_ENV}")
endforeach()
