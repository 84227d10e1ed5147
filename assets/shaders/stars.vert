// Background stars at infinity: rotation part of the view only, size and brightness per star.
#version 330 core
layout(location = 0) in vec3 a_dir;
layout(location = 1) in vec2 a_size_brightness;
uniform mat4 u_rot_proj;
out float v_brightness;
void main() {
  gl_Position = u_rot_proj * vec4(a_dir, 0.0);
  gl_Position.z = gl_Position.w * 0.999999;
  gl_PointSize = a_size_brightness.x;
  v_brightness = a_size_brightness.y;
}
