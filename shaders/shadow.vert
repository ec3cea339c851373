#version 330 core
// Shadow-map pass: depth only, same vertex and instance layout as scene.vert.
layout(location = 0) in vec3 a_pos;
layout(location = 4) in vec4 i_model0;
layout(location = 5) in vec4 i_model1;
layout(location = 6) in vec4 i_model2;
layout(location = 7) in vec4 i_model3;

uniform mat4 u_clip_from_W;

void main() {
  mat4 model = mat4(i_model0, i_model1, i_model2, i_model3);
  gl_Position = u_clip_from_W * (model * vec4(a_pos, 1.0));
}
