#version 330 core
// Scene pass, per fragment: point lights, the floor checker, shadow-map lookups (hardware 2x2
// PCF on a depth texture array, one layer per shadowed light; outside a map is lit) and the
// output encoding: linear radiance clamped to [0, 1], or sRGB-encoded when FORMSIM_SRGB is 1.
// The renderer prepends FORMSIM_SHADOW_COUNT, FORMSIM_POINT_COUNT and FORMSIM_SRGB after this
// #version line.
//
// Point lights (Blinn-Phong like the directional ones in scene.vert, white specular, no
// shadows): radiance colour * intensity / (1 + (d / falloff_m)^2) at distance d. They are lit
// per fragment because that falloff varies across a face; without point lights none of this
// is compiled, so the default path costs nothing more.
in vec3 v_color;
in vec3 v_checker;
#if FORMSIM_SHADOW_COUNT > 0
in vec3 v_shadowed_color[FORMSIM_SHADOW_COUNT];
in vec3 v_shadow_coord[FORMSIM_SHADOW_COUNT];
uniform sampler2DArrayShadow u_shadow_maps;
uniform float u_shadow_limit[FORMSIM_SHADOW_COUNT];  // the used part of each map: [0, limit)^2
#endif
#if FORMSIM_POINT_COUNT > 0
in vec3 v_p_W;
in vec3 v_normal_W;
in vec3 v_albedo;
in vec2 v_specular;  // strength, shininess
uniform vec4 u_eye_W;  // as in scene.vert
uniform vec3 u_point_W[FORMSIM_POINT_COUNT];
uniform vec3 u_point_radiance[FORMSIM_POINT_COUNT];        // colour * intensity
uniform float u_point_inv_falloff2[FORMSIM_POINT_COUNT];  // 1 / falloff_m^2
#endif
uniform float u_checker_period_m;

out vec4 o_color;

void main() {
  vec3 c = v_color;
#if FORMSIM_SHADOW_COUNT > 0
  for (int i = 0; i < FORMSIM_SHADOW_COUNT; ++i) {
    vec3 s = v_shadow_coord[i];
    // Past the far plane (the floor under the casters) compares as the far plane itself; the
    // border (depth 1) and the limit make everything outside the casters' region lit.
    float inside = step(s.x, u_shadow_limit[i]) * step(s.y, u_shadow_limit[i]);
    float lit = texture(u_shadow_maps, vec4(s.xy, float(i), clamp(s.z, 0.0, 1.0)));
    c += mix(1.0, lit, inside) * v_shadowed_color[i];
  }
#endif
#if FORMSIM_POINT_COUNT > 0
  vec3 n = normalize(v_normal_W);
  vec3 to_eye = u_eye_W.w > 0.5 ? normalize(u_eye_W.xyz - v_p_W) : u_eye_W.xyz;
  for (int i = 0; i < FORMSIM_POINT_COUNT; ++i) {
    vec3 d = u_point_W[i] - v_p_W;
    float d2 = max(dot(d, d), 1e-12);
    vec3 l = d * inversesqrt(d2);
    vec3 radiance = u_point_radiance[i] / (1.0 + d2 * u_point_inv_falloff2[i]);
    float n_l = dot(n, l);
    float highlight = step(0.0, n_l) * v_specular.x *
                      pow(max(dot(n, normalize(l + to_eye)), 0.0), v_specular.y);
    c += radiance * (v_albedo * max(n_l, 0.0) + highlight);
  }
#endif
  // Checker: the floor's albedo times 1 +- contrast on alternate squares (contrast is 0 off the
  // floor, and the floor has no specular term, so scaling the colour scales the albedo).
  vec2 cell = floor(v_checker.xy / u_checker_period_m);
  float parity = mod(cell.x + cell.y, 2.0);  // 0 or 1
  c *= 1.0 + v_checker.z * (2.0 * parity - 1.0);
  c = clamp(c, 0.0, 1.0);
#if FORMSIM_SRGB
  c = mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
#endif
  o_color = vec4(c, 1.0);
}
