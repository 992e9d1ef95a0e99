// termios2: the slave's rate as the node set it, any value (BOTHER) included.
#include <asm/ioctls.h>
#include <asm/termbits.h>
#include <sys/ioctl.h>

#include <cstdint>

namespace ugv::hostsim::plant {

uint32_t termios2_ospeed(int fd) {
  struct termios2 t {};
  if (ioctl(fd, TCGETS2, &t) != 0) return 0;
  return t.c_ospeed;
}

}  // namespace ugv::hostsim::plant
