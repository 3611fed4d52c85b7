#include "crumple/render/window.hpp"

#include <GLFW/glfw3.h>

#include <stdexcept>
#include <string>

namespace crumple::render {

namespace {
std::string lastGlfwError() {
  const char* description = nullptr;
  glfwGetError(&description);
  return description ? description : "unknown GLFW error";
}
}  // namespace

Window::Window(const WindowSettings& settings) {
  if (!glfwInit()) throw std::runtime_error("cannot open a window: " + lastGlfwError());
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_RESIZABLE, settings.resizable ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_VISIBLE, settings.visible ? GLFW_TRUE : GLFW_FALSE);
  window_ = glfwCreateWindow(settings.width, settings.height, settings.title.c_str(), nullptr, nullptr);
  if (!window_) {
    const std::string reason = lastGlfwError();
    glfwTerminate();
    throw std::runtime_error("cannot create a GL 3.3 window: " + reason);
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(settings.vsync ? 1 : 0);
  windowedWidth_ = settings.width;
  windowedHeight_ = settings.height;
  if (settings.fullscreen) setFullscreen(true);
}

bool Window::fullscreen() const { return glfwGetWindowMonitor(window_) != nullptr; }

void Window::setFullscreen(bool on) {
  if (on == fullscreen()) return;
  if (on) {
    GLFWmonitor* monitor = glfwGetPrimaryMonitor();
    const GLFWvidmode* mode = monitor ? glfwGetVideoMode(monitor) : nullptr;
    if (!mode) return;  // no monitor to fill (some virtual displays): stay windowed
    glfwGetWindowPos(window_, &windowedX_, &windowedY_);
    glfwGetWindowSize(window_, &windowedWidth_, &windowedHeight_);
    glfwSetWindowMonitor(window_, monitor, 0, 0, mode->width, mode->height, mode->refreshRate);
  } else {
    glfwSetWindowMonitor(window_, nullptr, windowedX_, windowedY_, windowedWidth_, windowedHeight_, GLFW_DONT_CARE);
  }
}

int Window::windowedWidth() const {
  if (fullscreen()) return windowedWidth_;
  int w = 0, h = 0;
  glfwGetWindowSize(window_, &w, &h);
  return w;
}

int Window::windowedHeight() const {
  if (fullscreen()) return windowedHeight_;
  int w = 0, h = 0;
  glfwGetWindowSize(window_, &w, &h);
  return h;
}

Window::~Window() {
  glfwDestroyWindow(window_);
  glfwTerminate();
}

int Window::width() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return w;
}

int Window::height() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return h;
}

bool Window::closeRequested() const { return glfwWindowShouldClose(window_); }
void Window::swapBuffers() { glfwSwapBuffers(window_); }
void Window::makeContextCurrent() { glfwMakeContextCurrent(window_); }
void Window::pollEvents() { glfwPollEvents(); }

}  // namespace crumple::render
