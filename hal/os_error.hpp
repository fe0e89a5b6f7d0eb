#pragma once
// OsError: the one error of the HAL's Linux transports when a system call
// fails (socket, bind, setsockopt, write, ...): the errno and the call, so
// the start-up message can say "bind: Address already in use". Static
// strings only: it is returned on the control cycle's thread too.
// The Modbus transport adds the protocol's own error (hal/modbus_master.hpp).
namespace ovicut::hal {

struct OsError {
  int err = 0;            // errno
  const char* what = "";  // the call that failed, static storage
};

}  // namespace ovicut::hal
