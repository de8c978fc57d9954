// x11_screenshot OUT.png: the root window of $DISPLAY (an xvfb screen in tests/ros/rviz.sh) as a
// png, and how much of it is coloured: prints {"width": w, "height": h, "coloured": fraction}, a
// pixel being coloured when its channels differ by more than 80 (rviz's rainbow point cloud and
// the markers are; qt's grey widgets, the grey background and the white robot are not)
#include <algorithm>
#include <cstdio>
#include <vector>

#include <X11/Xlib.h>
#include <X11/Xutil.h>

#include "engine/common/error.h"
#include "engine/common/png.h"

namespace {

// the shift that brings a visual's channel mask down to its low byte
int ShiftOf(unsigned long mask) {
  int shift = 0;
  while (mask && !(mask & 1UL)) {
    mask >>= 1;
    ++shift;
  }
  return shift;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: x11_screenshot OUT.png\n");
    return 2;
  }
  Display* display = XOpenDisplay(nullptr);
  if (!display) {
    std::fprintf(stderr, "x11_screenshot: cannot open display (is DISPLAY set?)\n");
    return 1;
  }
  const Window root = DefaultRootWindow(display);
  XWindowAttributes attributes;
  XGetWindowAttributes(display, root, &attributes);
  XImage* image = XGetImage(display, root, 0, 0, static_cast<unsigned>(attributes.width),
                            static_cast<unsigned>(attributes.height), AllPlanes, ZPixmap);
  if (!image) {
    std::fprintf(stderr, "x11_screenshot: XGetImage failed\n");
    XCloseDisplay(display);
    return 1;
  }
  const int w = image->width, h = image->height;
  const int rs = ShiftOf(image->red_mask), gs = ShiftOf(image->green_mask), bs = ShiftOf(image->blue_mask);
  std::vector<unsigned char> rgb(static_cast<size_t>(w) * h * 3);
  long coloured = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const unsigned long p = XGetPixel(image, x, y);
      unsigned char* o = &rgb[(static_cast<size_t>(y) * w + x) * 3];
      o[0] = static_cast<unsigned char>((p & image->red_mask) >> rs);
      o[1] = static_cast<unsigned char>((p & image->green_mask) >> gs);
      o[2] = static_cast<unsigned char>((p & image->blue_mask) >> bs);
      coloured += std::max({o[0], o[1], o[2]}) - std::min({o[0], o[1], o[2]}) > 80;
    }
  }
  XDestroyImage(image);
  XCloseDisplay(display);
  try {
    pushtamp::WritePng(argv[1], w, h, pushtamp::PngFormat::kRgb8, rgb.data(), static_cast<int64_t>(w) * 3);
  } catch (const pushtamp::Error& e) {
    std::fprintf(stderr, "x11_screenshot: %s\n", e.what());
    return 1;
  }
  std::printf("{\"width\": %d, \"height\": %d, \"coloured\": %.5f}\n", w, h, static_cast<double>(coloured) / (static_cast<double>(w) * h));
  return 0;
}
