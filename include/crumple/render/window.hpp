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
  bool resizable = true;    // the renderer follows the framebuffer's size (Renderer::resize)
  bool fullscreen = false;  // on the primary monitor at its current mode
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
  bool fullscreen() const;
  // Fullscreen on the primary monitor, or back to the windowed size it had before.
  void setFullscreen(bool on);
  // Windowed size (pixels), as it was before going fullscreen when fullscreen.
  int windowedWidth() const;
  int windowedHeight() const;
  void swapBuffers();
  // Makes the window's GL context current again (a Renderer that shut down released it).
  void makeContextCurrent();
  void pollEvents();

 private:
  GLFWwindow* window_ = nullptr;
  int windowedX_ = 0, windowedY_ = 0, windowedWidth_ = 0, windowedHeight_ = 0;
};

}  // namespace crumple::render
