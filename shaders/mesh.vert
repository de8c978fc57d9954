#version 330 core
// one mesh instance: model to world, world to camera (C: x right, y down, z forward),
// camera to clip (render/camera.h)
layout(location = 0) in vec3 position_M;
layout(location = 1) in vec3 normal_M;

uniform mat4 u_X_WM;
uniform mat3 u_normal_WM;
uniform mat4 u_view;
uniform mat4 u_projection;

out vec3 v_p_W;
out vec3 v_n_W;

void main() {
  vec4 p_W = u_X_WM * vec4(position_M, 1.0);
  v_p_W = p_W.xyz;
  v_n_W = u_normal_WM * normal_M;
  gl_Position = u_projection * (u_view * p_W);
}
