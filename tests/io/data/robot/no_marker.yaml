name: no_marker_bot
visual_mesh: no_marker.obj
