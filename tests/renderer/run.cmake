# Builds examples/renderer against the installed package, renders a built-in room from the sidecar
# camera beside its scene file, and checks the images with image_check (CHECK):
#   not black: mean and variance above bounds computed from the scene by `epobvh trace` (EPOBVH)
#   deterministic: the same seed twice, and 1 against 2 threads, give the same bytes
#   the tree does not show: sah and epo with spatial splits differ only in a few pixels
#   the checks can fail: another seed changes many pixels
set(W 96)
set(H 72)
set(SPP 4)
# In millionths of the pixels: those whose nearest hit may be a tie between two triangles.
set(TOLERANCE 5000)

function(run_checked)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc)
    list(JOIN ARGN " " cmd)
    message(FATAL_ERROR "${cmd}: exit ${rc}\n${out}${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
run_checked(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
run_checked(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/renderer -B ${WORK_DIR}/build -G ${GENERATOR}
            -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
            "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}")
run_checked(${CMAKE_COMMAND} --build ${WORK_DIR}/build)

set(scene ${WORK_DIR}/room.ply)
run_checked(${EPOBVH} scene "builtin:room?tris=20000&seed=3" -o ${scene})
file(WRITE ${WORK_DIR}/room.camera "# inside, from a corner\neye=2,1.7,2 target=18,1.2,18 fov=70\n")

function(render name)
  run_checked(${WORK_DIR}/build/renderer ${scene} --width ${W} --height ${H} --spp ${SPP}
              -o ${WORK_DIR}/${name}.png ${ARGN})
  message(STATUS "${name}: ${out}")
endfunction()
render(sah1 --builder sah --seed 1 --threads 1)
render(sah1_again --builder sah --seed 1 --threads 2)
render(sah1_2threads --builder sah --seed 1 --threads 2)
render(epo1 --builder epo --spatial-splits --seed 1 --threads 2)
render(sah2 --builder sah --seed 2 --threads 2)

function(same_bytes a b)
  file(SHA256 ${WORK_DIR}/${a}.png ha)
  file(SHA256 ${WORK_DIR}/${b}.png hb)
  if(NOT ha STREQUAL hb)
    message(FATAL_ERROR "${a}.png and ${b}.png differ")
  endif()
endfunction()
same_bytes(sah1_again sah1_2threads)
same_bytes(sah1 sah1_2threads)

function(differing a b)  # sets `fraction`
  run_checked(${CHECK} diff ${WORK_DIR}/${a}.png ${WORK_DIR}/${b}.png)
  string(REGEX MATCH "differing ([0-9]+) of ([0-9]+)" _ "${out}")
  math(EXPR millionths "${CMAKE_MATCH_1} * 1000000 / ${CMAKE_MATCH_2}")
  set(fraction ${millionths} PARENT_SCOPE)
  message(STATUS "${a} vs ${b}: ${out}")
endfunction()
differing(sah1 epo1)
if(fraction GREATER TOLERANCE)
  message(FATAL_ERROR "sah and epo images differ in ${fraction} millionths of the pixels")
endif()
differing(sah1 sah2)
if(NOT fraction GREATER TOLERANCE)
  message(FATAL_ERROR "seeds 1 and 2 give nearly the same image: the checks cannot fail")
endif()

# The bounds from the scene: h, the fraction of camera rays that hit, and p, the unoccluded
# fraction of epobvh's ao rays (the renderer's occlusion distance is theirs, 0.1 of the
# diagonal). A pixel's mean is then about h p, and its variance at least h p (1 - p) / SPP (the
# variance of a mean of SPP Bernoulli samples whose probabilities average p); half of each is
# required, for the difference between the ao rays' origins (uniform by area) and the visible
# points.
run_checked(${EPOBVH} trace ${scene} --builder sah --rays primary:${W}x${H},ao:20000
            --no-embree-check --json ${WORK_DIR}/trace.json)
file(READ ${WORK_DIR}/trace.json json)
foreach(i 0 1)
  string(JSON kind GET "${json}" trees 0 rays ${i} kind)
  string(JSON rays GET "${json}" trees 0 rays ${i} rays)
  string(JSON hits GET "${json}" trees 0 rays ${i} hits)
  set(${kind}_rays ${rays})
  set(${kind}_hits ${hits})
endforeach()
run_checked(${CHECK} stats ${WORK_DIR}/sah1.png)
string(REGEX MATCH "mean ([0-9.]+) variance ([0-9.]+)" _ "${out}")
set(mean ${CMAKE_MATCH_1})
set(variance ${CMAKE_MATCH_2})
# CMake's math is integer: compare in millionths.
math(EXPR h_m "${primary_hits} * 1000000 / ${primary_rays}")
math(EXPR p_m "(${ao_rays} - ${ao_hits}) * 1000000 / ${ao_rays}")
math(EXPR mean_bound "${h_m} * ${p_m} / 1000000 / 2")
math(EXPR variance_bound "${h_m} * ${p_m} / 1000000 * (1000000 - ${p_m}) / 1000000 / ${SPP} / 2")
string(REGEX REPLACE "^0*([0-9]*)\\.([0-9]*)$" "\\1\\2" mean_m "${mean}")
string(REGEX REPLACE "^0*([0-9]*)\\.([0-9]*)$" "\\1\\2" variance_m "${variance}")
message(STATUS "image mean ${mean} (bound ${mean_bound}e-6), variance ${variance} (bound "
               "${variance_bound}e-6); camera hits ${h_m}e-6, unoccluded ao ${p_m}e-6")
if(NOT mean_m GREATER mean_bound OR NOT variance_m GREATER variance_bound)
  message(FATAL_ERROR "the image is too dark or too flat for the scene")
endif()
