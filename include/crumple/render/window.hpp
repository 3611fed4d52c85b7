#pragma once
// The game window: GLFW owns it, with a GL 3.3 core context that Ogre renders into.
#include <string>

struct GLFWwindow;

namespace crumple::render {

struct WindowSettings {
  int width = 1280;         // pixels
  int height = 720;         // pixels
  std::string title = "Crumple";
  bool vsync = true;        // off for benchmarks, so frame times measure work, not the display
  bool visible = true;
};

// RAII owner of the GLFW library and one window. Throws std::runtime_error (one line) when there is
// no display or no GL 3.3 context.
class Window {
 public:
  explicit Window(const WindowSettings& settings);
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  GLFWwindow* handle() const { return window_; }
  int width() const;
  int height() const;
  bool closeRequested() const;
  void swapBuffers();
  void pollEvents();

 private:
  GLFWwindow* window_ = nullptr;
};

}  // namespace crumple::render
