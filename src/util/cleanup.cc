#include "rigcal/util/cleanup.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <climits>
#include <cstring>
#include <mutex>

namespace rigcal {
namespace {

constexpr int kSlots = 4096;

struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being written, 2 registered
  bool folder = false;
  long long order = 0;
  char path[PATH_MAX] = {};
};

Slot g_slots[kSlots];
std::atomic<long long> g_order{0};
std::mutex g_mutex;  // registration only; the handler never locks

void OnSignal(int sig) {
  // Newest first: files inside a folder go before the folder.
  for (;;) {
    int newest = -1;
    long long best = -1;
    for (int i = 0; i < kSlots; ++i) {
      if (g_slots[i].state.load(std::memory_order_acquire) == 2 && g_slots[i].order > best) {
        best = g_slots[i].order;
        newest = i;
      }
    }
    if (newest < 0) break;
    Slot& s = g_slots[newest];
    if (s.folder) {
      ::rmdir(s.path);
    } else {
      ::unlink(s.path);
    }
    s.state.store(0, std::memory_order_release);
  }
  _exit(128 + sig);
}

}  // namespace

void InstallCleanupOnSignal() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction action;
    std::memset(&action, 0, sizeof(action));
    action.sa_handler = OnSignal;
    sigemptyset(&action.sa_mask);
    sigaddset(&action.sa_mask, SIGINT);
    sigaddset(&action.sa_mask, SIGTERM);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
  });
}

int RegisterCleanup(const std::string& path, bool folder) {
  if (path.size() >= PATH_MAX) return -1;
  std::lock_guard<std::mutex> lock(g_mutex);
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!g_slots[i].state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
    g_slots[i].folder = folder;
    g_slots[i].order = ++g_order;
    g_slots[i].state.store(2, std::memory_order_release);
    return i;
  }
  return -1;
}

void UnregisterCleanup(int handle) {
  if (handle < 0 || handle >= kSlots) return;
  g_slots[handle].state.store(0, std::memory_order_release);
}

}  // namespace rigcal
