#pragma once
// The live window's platform layer: a GLFW window with an OpenGL 3.3 core context and Dear
// ImGui on it (its GLFW and OpenGL 3 backends), RGB images as textures, and screenshots of the
// whole window. One per process, on the thread that made it (GLFW's main-thread rule).

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>

struct GLFWwindow;

namespace hapnav::apps {

/// No window could be opened (no display, no OpenGL 3.3 there): what() is one line saying why.
class DisplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An RGB8 image on the GPU, for ImGui::Image or a draw list's AddImage.
class Texture {
 public:
  Texture() = default;
  ~Texture();
  Texture(const Texture&) = delete;
  Texture& operator=(const Texture&) = delete;
  /// Uploads `rgb` (CV_8UC3, continuous or not), replacing what was there. Needs the window's context.
  void Upload(const cv::Mat& rgb);
  void* id() const { return reinterpret_cast<void*>(static_cast<std::uintptr_t>(texture_)); }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  unsigned texture_ = 0;
  int width_ = 0, height_ = 0;
};

class LiveWindow {
 public:
  /// Opens a window of `width`×`height` screen pixels titled `title`, makes its context current and
  /// starts ImGui (dark style, no imgui.ini written). Throws DisplayError naming the display
  /// ($DISPLAY) and GLFW's reason when there is none or it cannot give OpenGL 3.3.
  LiveWindow(int width, int height, const std::string& title);
  /// Whether a display can be opened at all (GLFW starts and ends); throws DisplayError when not.
  /// No window is made, so it costs a connection to the display only.
  static void CheckDisplay();
  /// Shuts ImGui and its backends down, destroys the window and ends GLFW.
  ~LiveWindow();
  LiveWindow(const LiveWindow&) = delete;
  LiveWindow& operator=(const LiveWindow&) = delete;

  /// Polls the window's events and starts an ImGui frame.
  void BeginFrame();
  /// Renders the frame's ImGui draw data into the back buffer (cleared first). Does not swap.
  void Render();
  /// Shows the rendered frame.
  void Present();
  /// The back buffer as rendered by Render (framebuffer pixels, top row first) as RGB8.
  cv::Mat ReadPixels() const;
  /// Whether the user closed the window (its close button).
  bool ShouldClose() const;
  /// Whether key `glfw_key` (a GLFW_KEY_* code) is held now.
  bool KeyHeld(int glfw_key) const;
  GLFWwindow* handle() const { return window_; }

 private:
  GLFWwindow* window_ = nullptr;
};

/// Writes `rgb` (CV_8UC3) to `file` as PNG. Throws std::runtime_error naming the file when it cannot.
void WritePng(const cv::Mat& rgb, const std::filesystem::path& file);

}  // namespace hapnav::apps
