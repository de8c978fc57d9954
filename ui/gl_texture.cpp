#include "ui/gl_texture.h"

#include <string>

#include <opencv2/core.hpp>

#include "engine/common/error.h"
#include "engine/render/gl.h"

namespace pushtamp::ui {

Texture::~Texture() { Clear(); }

void Texture::Clear() {
  if (id_ != 0) glDeleteTextures(1, &id_);
  id_ = 0;
  width_px_ = height_px_ = 0;
}

void Texture::Upload(const cv::Mat& image) {
  if (image.empty()) {
    Clear();
    return;
  }
  cv::Mat rgba(image.rows, image.cols, CV_8UC4);
  if (image.type() == CV_8UC3) {
    for (int r = 0; r < image.rows; ++r) {
      for (int c = 0; c < image.cols; ++c) {
        const cv::Vec3b p = image.at<cv::Vec3b>(r, c);
        rgba.at<cv::Vec4b>(r, c) = cv::Vec4b(p[0], p[1], p[2], 255);
      }
    }
  } else if (image.type() == CV_8U) {
    // binary images hold 0 / 1; stretch them so 1 shows white
    double max_value = 0.0;
    cv::minMaxLoc(image, nullptr, &max_value);
    const int scale = max_value <= 1.0 ? 255 : 1;
    for (int r = 0; r < image.rows; ++r) {
      for (int c = 0; c < image.cols; ++c) {
        const auto v = static_cast<unsigned char>(image.at<unsigned char>(r, c) * scale);
        rgba.at<cv::Vec4b>(r, c) = cv::Vec4b(v, v, v, 255);
      }
    }
  } else {
    throw Error("texture upload: expected a CV_8U or CV_8UC3 image, got type " + std::to_string(image.type()));
  }
  if (id_ == 0) glGenTextures(1, &id_);
  glBindTexture(GL_TEXTURE_2D, id_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.cols, image.rows, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
  glBindTexture(GL_TEXTURE_2D, 0);
  width_px_ = image.cols;
  height_px_ = image.rows;
  render::CheckGlError("texture upload");
}

ColorTarget::ColorTarget(int width_px, int height_px) : width_px_(width_px), height_px_(height_px) {
  if (width_px <= 0 || height_px <= 0) throw Error("colour target: size must be positive");
  glGenFramebuffers(1, &fbo_);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glGenTextures(1, &color_);
  glBindTexture(GL_TEXTURE_2D, color_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width_px, height_px, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);
  glBindTexture(GL_TEXTURE_2D, 0);
  glGenRenderbuffers(1, &depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, depth_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width_px, height_px);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw Error("colour target: framebuffer incomplete (status " + std::to_string(status) + ")");
  }
  render::CheckGlError("colour target");
}

ColorTarget::~ColorTarget() {
  glDeleteRenderbuffers(1, &depth_);
  glDeleteTextures(1, &color_);
  glDeleteFramebuffers(1, &fbo_);
}

void ColorTarget::BindAndClear(const Eigen::Vector4f& rgba) {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  const GLenum buffers[] = {GL_COLOR_ATTACHMENT0};
  glDrawBuffers(1, buffers);
  glViewport(0, 0, width_px_, height_px_);
  glClearColor(rgba.x(), rgba.y(), rgba.z(), rgba.w());
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

cv::Mat ColorTarget::ReadRgb() const {
  cv::Mat rgb(height_px_, width_px_, CV_8UC3);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glPixelStorei(GL_PACK_ROW_LENGTH, 0);
  cv::Mat flipped(height_px_, width_px_, CV_8UC3);
  glReadPixels(0, 0, width_px_, height_px_, GL_RGB, GL_UNSIGNED_BYTE, flipped.data);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  render::CheckGlError("colour target read");
  // gl rows run bottom-up
  for (int r = 0; r < height_px_; ++r) flipped.row(height_px_ - 1 - r).copyTo(rgb.row(r));
  return rgb;
}

}  // namespace pushtamp::ui
