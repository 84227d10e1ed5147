// Wide lines, stage 1: clip position, colour and arc length (for dashes) per vertex.
#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec4 a_color;
layout(location = 2) in float a_dist;
uniform mat4 u_view_proj;
out vec4 g_color;
out float g_dist;
void main() {
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
  g_color = a_color;
  g_dist = a_dist;
}
