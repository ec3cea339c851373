#version 330 core
// Scene pass, lit per vertex (Gouraud): llvmpipe's cost is in the fragment shader (about 90 %
// of a frame with per-fragment lighting, measured), while the flat-faced low-poly meshes and
// directional lights give the same diffuse term per vertex as per fragment. Blinn-Phong:
// albedo * (ambient + sum of diffuse) + white specular, linear RGB. Lights 0..SHADOW_COUNT-1
// are the shadowed ones; their terms are passed on separately so that the fragment shader can
// scale them by the shadow-map lookup.
//
// The renderer prepends (after this #version line) FORMSIM_LIGHT_COUNT, FORMSIM_SHADOW_COUNT
// and FORMSIM_POINT_COUNT, so loops are unrolled and nothing is computed for absent lights.
//
// Point lights are shaded per fragment (scene.frag): their falloff and direction change across
// a face, and the floor is a few huge triangles, so per-vertex values would be wrong. This
// shader only passes on what they need, and only when the world has point lights.
//
// Every draw is instanced: per-instance data is the body's rigid model matrix and an albedo
// override (a = 1 replaces the vertex albedo: the robots' id-coloured markers). Static geometry
// is drawn as one instance of the identity.
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_albedo;
layout(location = 3) in vec3 a_material;  // specular strength, shininess, checker contrast
layout(location = 4) in vec4 i_model0;    // model matrix columns
layout(location = 5) in vec4 i_model1;
layout(location = 6) in vec4 i_model2;
layout(location = 7) in vec4 i_model3;
layout(location = 8) in vec4 i_albedo;

uniform mat4 u_clip_from_W;
uniform vec4 u_eye_W;     // w = 1: eye position; w = 0: unit direction toward the (ortho) viewer
uniform bool u_two_sided;  // light the side facing the viewer (meshes drawn without culling)
uniform vec3 u_ambient;    // colour * intensity
#if FORMSIM_LIGHT_COUNT > 0
uniform vec3 u_light_to[FORMSIM_LIGHT_COUNT];        // unit vector toward the light
uniform vec3 u_light_radiance[FORMSIM_LIGHT_COUNT];  // colour * intensity
#endif

// As few varyings as possible: llvmpipe's per-triangle setup cost grows with their number.
out vec3 v_color;    // ambient and unshadowed lights: albedo * irradiance + specular
out vec3 v_checker;  // world x, y and floor-checker contrast (the floor has no specular term)
#if FORMSIM_SHADOW_COUNT > 0
uniform mat4 u_shadow_from_W[FORMSIM_SHADOW_COUNT];  // world -> shadow-map [0,1]^3 (affine)
out vec3 v_shadowed_color[FORMSIM_SHADOW_COUNT];     // what each shadowed light adds when lit
out vec3 v_shadow_coord[FORMSIM_SHADOW_COUNT];
#endif
#if FORMSIM_POINT_COUNT > 0
out vec3 v_p_W;       // world position
out vec3 v_normal_W;  // world normal, already turned toward the viewer on two-sided meshes
out vec3 v_albedo;
out vec2 v_specular;  // specular strength, shininess
#endif

#if FORMSIM_LIGHT_COUNT > 0
vec3 diffuse_from(int i, vec3 n) { return u_light_radiance[i] * max(dot(n, u_light_to[i]), 0.0); }

vec3 specular_from(int i, vec3 n, vec3 to_eye, float strength, float shininess) {
  vec3 h = normalize(u_light_to[i] + to_eye);
  float facing = step(0.0, dot(n, u_light_to[i]));  // no highlight on the unlit side
  return u_light_radiance[i] * (facing * strength * pow(max(dot(n, h), 0.0), shininess));
}
#endif

void main() {
  mat4 model = mat4(i_model0, i_model1, i_model2, i_model3);
  vec4 p_W = model * vec4(a_pos, 1.0);
  gl_Position = u_clip_from_W * p_W;

  vec3 n = normalize(mat3(model) * a_normal);  // rigid: no inverse-transpose needed
  vec3 to_eye = u_eye_W.w > 0.5 ? normalize(u_eye_W.xyz - p_W.xyz) : u_eye_W.xyz;
  if (u_two_sided && dot(n, to_eye) < 0.0) n = -n;

  vec3 albedo = mix(a_albedo, i_albedo.rgb, i_albedo.a);
  v_checker = vec3(p_W.xy, a_material.z);
  v_color = albedo * u_ambient;
  float shininess = max(a_material.y, 1.0);
#if FORMSIM_POINT_COUNT > 0
  v_p_W = p_W.xyz;
  v_normal_W = n;
  v_albedo = albedo;
  v_specular = vec2(a_material.x, shininess);
#endif
#if FORMSIM_SHADOW_COUNT > 0
  for (int i = 0; i < FORMSIM_SHADOW_COUNT; ++i) {
    v_shadowed_color[i] = albedo * diffuse_from(i, n) +
                          specular_from(i, n, to_eye, a_material.x, shininess);
    v_shadow_coord[i] = (u_shadow_from_W[i] * p_W).xyz;
  }
#endif
#if FORMSIM_LIGHT_COUNT > FORMSIM_SHADOW_COUNT
  for (int i = FORMSIM_SHADOW_COUNT; i < FORMSIM_LIGHT_COUNT; ++i) {
    v_color += albedo * diffuse_from(i, n) + specular_from(i, n, to_eye, a_material.x, shininess);
  }
#endif
}
