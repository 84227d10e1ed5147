// Wide lines, stage 2: each segment becomes a screen-space quad u_width pixels wide, extended by
// half a width at both ends so consecutive segments join without gaps. Clipped at the near plane.
#version 330 core
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
in vec4 g_color[];
in float g_dist[];
uniform vec2 u_viewport;    // [px]
uniform float u_width;      // [px]
uniform float u_depth_bias; // NDC depth pulled towards the camera (draw order of coplanar lines)
out vec4 f_color;
out float f_dist;
void main() {
  vec4 p0 = gl_in[0].gl_Position, p1 = gl_in[1].gl_Position;
  vec4 c0 = g_color[0], c1 = g_color[1];
  float d0 = g_dist[0], d1 = g_dist[1];
  const float eps = 1e-5;
  if (p0.w < eps && p1.w < eps) return;
  if (p0.w < eps) { float a = (eps - p0.w) / (p1.w - p0.w); p0 = mix(p0, p1, a); c0 = mix(c0, c1, a); d0 = mix(d0, d1, a); }
  if (p1.w < eps) { float a = (eps - p1.w) / (p0.w - p1.w); p1 = mix(p1, p0, a); c1 = mix(c1, c0, a); d1 = mix(d1, d0, a); }
  vec2 half_vp = 0.5 * u_viewport;
  vec2 s0 = p0.xy / p0.w * half_vp, s1 = p1.xy / p1.w * half_vp;
  vec2 d = s1 - s0;
  float len = length(d);
  d = len > 1e-6 ? d / len : vec2(1.0, 0.0);
  vec2 side = vec2(-d.y, d.x) * (0.5 * u_width);
  vec2 along = d * (0.5 * u_width);
  vec2 q[4] = vec2[4](s0 - along + side, s0 - along - side, s1 + along + side, s1 + along - side);
  for (int k = 0; k < 4; ++k) {
    vec4 p = k < 2 ? p0 : p1;
    gl_Position = vec4(q[k] / half_vp * p.w, p.z - u_depth_bias * p.w, p.w);
    f_color = k < 2 ? c0 : c1;
    f_dist = k < 2 ? d0 : d1;
    EmitVertex();
  }
  EndPrimitive();
}
