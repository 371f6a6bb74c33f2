#include "apps/live/live_window.h"

#include <GL/gl.h>
#include <GLFW/glfw3.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <vector>

#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace hapnav::apps {
namespace {

// GLFW reports errors through a callback; the last one says why a call failed.
std::string& LastGlfwError() {
  static std::string last;
  return last;
}

void OnGlfwError(int /*code*/, const char* description) { LastGlfwError() = description ? description : "unknown"; }

std::string DisplayName() {
  const char* d = std::getenv("DISPLAY");
  return d && *d ? std::string("'") + d + "'" : std::string("(DISPLAY is not set)");
}

}  // namespace

Texture::~Texture() {
  if (texture_ != 0) glDeleteTextures(1, &texture_);
}

void Texture::Upload(const cv::Mat& rgb) {
  if (rgb.type() != CV_8UC3) throw std::invalid_argument("Texture::Upload: expected an RGB8 image (CV_8UC3)");
  const cv::Mat pixels = rgb.isContinuous() ? rgb : rgb.clone();
  if (texture_ == 0) glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, pixels.cols, pixels.rows, 0, GL_RGB, GL_UNSIGNED_BYTE, pixels.data);
  width_ = pixels.cols;
  height_ = pixels.rows;
}

void LiveWindow::CheckDisplay() {
  glfwSetErrorCallback(OnGlfwError);
  LastGlfwError().clear();
  if (!glfwInit()) {
    throw DisplayError("cannot open a window on display " + DisplayName() + ": " + LastGlfwError() +
                       " (run it on a desktop, or headless under xvfb-run -a)");
  }
  glfwTerminate();
}

LiveWindow::LiveWindow(int width, int height, const std::string& title) {
  // Mesa's software rasteriser draws on one thread unless told otherwise: its default, a thread
  // per core, takes the cores the 1 kHz loop needs.
  setenv("LP_NUM_THREADS", "1", 0);
  glfwSetErrorCallback(OnGlfwError);
  LastGlfwError().clear();
  if (!glfwInit()) {
    throw DisplayError("cannot open a window on display " + DisplayName() + ": " + LastGlfwError() +
                       " (run it on a desktop, or headless under xvfb-run -a)");
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    const std::string why = LastGlfwError();
    glfwTerminate();
    throw DisplayError("cannot open an OpenGL 3.3 window on display " + DisplayName() + ": " + why);
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(0);  // the frame rate is the window's own pacing, not the display's
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window_, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
}

LiveWindow::~LiveWindow() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window_);
  glfwTerminate();
}

void LiveWindow::BeginFrame() {
  glfwPollEvents();
  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
}

void LiveWindow::Render() {
  ImGui::Render();
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  glViewport(0, 0, w, h);
  glClearColor(0.08f, 0.08f, 0.09f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

void LiveWindow::Present() { glfwSwapBuffers(window_); }

cv::Mat LiveWindow::ReadPixels() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  cv::Mat bottom_up(h, w, CV_8UC3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, bottom_up.data);
  cv::Mat rgb;
  cv::flip(bottom_up, rgb, 0);
  return rgb;
}

bool LiveWindow::ShouldClose() const { return glfwWindowShouldClose(window_) != 0; }

bool LiveWindow::KeyHeld(int glfw_key) const { return glfwGetKey(window_, glfw_key) == GLFW_PRESS; }

void WritePng(const cv::Mat& rgb, const std::filesystem::path& file) {
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", bgr, png)) throw std::runtime_error("cannot encode the screenshot as PNG");
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  out.close();
  if (!out) throw std::runtime_error("cannot write the screenshot " + file.string());
}

}  // namespace hapnav::apps
