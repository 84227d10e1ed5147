// Materials: 0 Mars (equirectangular map, lon from n1 towards n2, soft terminator, thin sunlit limb glow), 1 lit
// (Lambert + Blinn specular, two-sided; u_sunlight < 1, the lit fraction in Mars' shadow, dims it), 2 unlit,
// 3 glow (soft halo, additive blending).
#version 330 core
in vec3 v_world;
in vec3 v_normal;
in vec2 v_uv;
uniform int u_material;
uniform vec4 u_color;
uniform vec3 u_sun;    // unit vector to the Sun
uniform vec3 u_eye;    // camera position [world]
uniform float u_spin;  // Mars rotation about n3 [rad]: shifts the map in longitude
uniform float u_sunlight;  // the Sun reaching the item (lit fraction nu, 1 in full Sun)
uniform sampler2D u_map;
out vec4 o_color;
const float PI = 3.14159265358979;

void main() {
  vec3 n = normalize(v_normal);
  vec3 V = normalize(u_eye - v_world);
  if (u_material == 0) {
    float ndl = dot(n, u_sun);
    float day = smoothstep(-0.04, 0.18, ndl) * (0.30 + 0.80 * max(ndl, 0.0));
    vec3 albedo = texture(u_map, vec2(v_uv.x - u_spin / (2.0 * PI), v_uv.y)).rgb;
    vec3 c = albedo * (day + 0.07) + vec3(0.006, 0.009, 0.02);
    float rim = pow(1.0 - max(dot(n, V), 0.0), 3.0);
    c += rim * vec3(0.85, 0.50, 0.32) * 0.55 * smoothstep(-0.15, 0.35, ndl);
    o_color = vec4(c, 1.0);
  } else if (u_material == 1) {
    if (dot(n, V) < 0.0) n = -n;
    float ndl = max(dot(n, u_sun), 0.0);
    vec3 h = normalize(u_sun + V);
    float spec = ndl > 0.0 ? pow(max(dot(n, h), 0.0), 40.0) : 0.0;
    vec3 c = u_color.rgb * (0.28 + 0.82 * ndl) + vec3(0.35) * spec;
    // In penumbra and umbra the direct light and the glint scale with nu and the ambient falls
    // from 0.28 to 0.08 (no Sun: the night side's faint light). Full Sun keeps the line above.
    if (u_sunlight < 1.0)
      c = u_color.rgb * (0.08 + 0.20 * u_sunlight + 0.82 * ndl * u_sunlight) + vec3(0.35) * spec * u_sunlight;
    o_color = vec4(c, u_color.a);
  } else if (u_material == 2) {
    o_color = u_color;
  } else {
    float f = pow(max(dot(n, V), 0.0), 2.0);
    o_color = vec4(u_color.rgb * u_color.a * f, 1.0);
  }
}
