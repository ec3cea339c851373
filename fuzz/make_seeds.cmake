# Seed corpora for the fuzz targets, from the files the repository ships (nothing large is
# committed): cmake -DSRC=<repo> -DOUT=<dir> -P make_seeds.cmake. Parts of an input are joined by
# the separator of fuzz_support.h.
set(sep "\n#---8<---\n")
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT}/world_loader_fuzz ${OUT}/robot_mesh_fuzz ${OUT}/sweep_spec_fuzz
     ${OUT}/blob_detector_fuzz ${OUT}/png_codec_fuzz ${OUT}/worker_protocol_fuzz)

# Worlds, as they are and with a few --set overrides of the kinds sweeps use.
file(GLOB worlds ${SRC}/worlds/*.yaml ${SRC}/worlds/paper/*.yaml ${SRC}/tests/io/data/worlds/*.yaml
     ${SRC}/tests/io/data/worlds/bad/*.yaml)
foreach(w IN LISTS worlds)
  get_filename_component(name ${w} NAME_WE)
  get_filename_component(dir ${w} DIRECTORY)
  get_filename_component(dir ${dir} NAME)
  file(COPY_FILE ${w} ${OUT}/world_loader_fuzz/${dir}-${name}.yaml)
endforeach()
file(READ ${SRC}/worlds/follow-n2.yaml follow)
file(WRITE ${OUT}/world_loader_fuzz/follow-n2-set.txt
     "${follow}${sep}duration.max_sim_s=5\nformation.initial=pair\ncamera.effects.read_noise_dn=10\n"
     "perception=oracle\nformation.custom.0.right_camangles_deg.0=45\nrobots.list.2.pose.x=-6\n"
     "detector.median_px=3\nlights.point.0={position_m: [0, 0, 3], intensity: 2}\n")

# Every fault kind scheduled by overrides (docs/world-format.md, events[].fault).
file(WRITE ${OUT}/world_loader_fuzz/follow-n2-faults.txt
     "${follow}${sep}events.0.at_time_s=1\nevents.0.fault={kind: camera_blackout, robots: [2], duration_s: 2}\n"
     "events.1.at_time_s=2\nevents.1.fault={kind: frozen_frame, robots: [2], duration_s: 1}\n"
     "events.2.at_conductor_travel_m=1\nevents.2.fault={kind: laser_failure, robots: [1, 2], duration_s: 1.5}\n"
     "events.3.at_time_s=3\nevents.3.fault={kind: pan_stuck, robots: [2], duration_s: 0.5}\n"
     "events.4.at_time_s=4\nevents.4.fault={kind: motor_failure, robots: [2], wheel: left}\n"
     "events.5.at_time_s=5\nevents.5.fault={kind: radio_partition, groups: [[1]], duration_s: 1}\n"
     "events.6.at_time_s=6\nevents.6.fault={kind: radio_jamming, robots: [1], duration_s: 1}\n")

# Robots with their meshes: the robot's visual_mesh renamed to the file the fuzzer writes.
function(robot_seed out yaml obj mtl)
  file(READ ${yaml} y)
  string(REGEX REPLACE "visual_mesh: *[^ \n]+" "visual_mesh: mesh.obj" y "${y}")
  # The input carries one mesh: the far body's section would name a file that is not there.
  string(REGEX REPLACE "far_visual:[^\n]*\n(  [^\n]*\n)*" "" y "${y}")
  file(READ ${obj} o)
  string(REGEX REPLACE "mtllib [^\n]+" "mtllib mesh.mtl" o "${o}")
  set(m "")
  if(mtl)
    file(READ ${mtl} m)
  endif()
  file(WRITE ${OUT}/robot_mesh_fuzz/${out} "${y}${sep}${o}${sep}${m}")
endfunction()
robot_seed(pioneer2dx.txt ${SRC}/models/pioneer2dx/pioneer2dx.yaml
           ${SRC}/models/pioneer2dx/pioneer2dx.obj ${SRC}/models/pioneer2dx/pioneer2dx.mtl)
robot_seed(test_robot.txt ${SRC}/tests/io/data/robot/test_robot.yaml
           ${SRC}/tests/io/data/robot/test_robot.obj ${SRC}/tests/io/data/robot/test_robot.mtl)
robot_seed(no_marker.txt ${SRC}/tests/io/data/robot/test_robot.yaml
           ${SRC}/tests/io/data/robot/no_marker.obj "")
file(GLOB robots ${SRC}/tests/io/data/robot/*.yaml)
foreach(r IN LISTS robots)
  get_filename_component(name ${r} NAME_WE)
  file(COPY_FILE ${r} ${OUT}/robot_mesh_fuzz/robot-${name}.yaml)
endforeach()
# The same test robot with its mesh as ASCII PLY (one marker triangle, one body triangle).
file(READ ${SRC}/tests/io/data/robot/test_robot.yaml y)
string(REGEX REPLACE "visual_mesh: *[^ \n]+" "visual_mesh: mesh.ply" y "${y}")
file(WRITE ${OUT}/robot_mesh_fuzz/test_robot_ply.txt "${y}${sep}"
     "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
     "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
     "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 2 3\n")

file(GLOB sweeps ${SRC}/sweeps/*.yaml)
foreach(s IN LISTS sweeps)
  get_filename_component(name ${s} NAME)
  file(COPY_FILE ${s} ${OUT}/sweep_spec_fuzz/${name})
endforeach()
# A small spec over a test world, so that a mutant loads a small robot model.
file(WRITE ${OUT}/sweep_spec_fuzz/small.yaml
     "name: small\nworlds: [../worlds/follow-n2.yaml]\nseeds: [1, 3]\n"
     "set: {duration.max_sim_s: 5}\nfactors:\n  detector.open_px: [0, 3]\n")

# The blob detector's input is bytes; one seed: pixels "~  ~" (RGBA 126, 32, 32, 126: a
# saturated red the default thresholds accept); its last bytes pick size, parameters and hues.
string(REPEAT "~  ~" 1024 px)
file(WRITE ${OUT}/blob_detector_fuzz/red.txt "${px}")

# PNG files as they are (the renderer's golden images: RGB, refused after the header), and a few small images to
# encode and corrupt (the target's second mode): size bytes, then pixels.
file(GLOB pngs ${SRC}/tests/render/golden/*.png)
foreach(p IN LISTS pngs)
  get_filename_component(name ${p} NAME)
  file(COPY_FILE ${p} ${OUT}/png_codec_fuzz/${name})
endforeach()
file(WRITE ${OUT}/png_codec_fuzz/small-a.txt "ab the pixels of a small frame, some text")
file(WRITE ${OUT}/png_codec_fuzz/small-b.txt "zz0123456789abcdefghijklmnopqrstuvwxyz0123456789")

# The pool's requests and its workers' answers (batch/worker_protocol.h); the first byte ("E", "a")
# sizes the chunks they arrive in.
file(WRITE ${OUT}/worker_protocol_fuzz/request.txt
     "Elog runs/a/seed-1/worker.log\narg run\narg worlds/a.yaml\narg --out\narg runs/a/seed-1\n"
     "arg --set\narg name=two\\nlines\\\\\nend\nlog x.log\nend\n")
file(WRITE ${OUT}/worker_protocol_fuzz/answers.txt "adone 0\ndone 2\ndone 0 last\ndone 137\n")
