#pragma once
// The error types every layer throws. The `heatnet` command maps them to exit codes:
// UsageError and InputError -> 2 (the user can fix the call or the file), everything else -> 1.
#include <stdexcept>
#include <string>

namespace heatnet {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Bad command-line usage: unknown flag, missing argument, value out of range.
struct UsageError : Error {
  using Error::Error;
};

// A file or data set that is missing, malformed or inconsistent. The message names the file.
struct InputError : Error {
  using Error::Error;
};

// A Vulkan call failed; the message holds the VkResult name, the call and file:line.
struct VulkanError : Error {
  using Error::Error;
};

struct NoDeviceError : VulkanError {
  using VulkanError::VulkanError;
};
struct DeviceLostError : VulkanError {
  using VulkanError::VulkanError;
};
struct OutOfMemoryError : VulkanError {
  using VulkanError::VulkanError;
};

// A validation-layer message under HEATNET_VALIDATE=1: each one is a bug in heatnet.
struct ValidationError : VulkanError {
  using VulkanError::VulkanError;
};

// A kernel called with arguments that do not match its shader (binding count, push-constant
// size, binding types): a programming error caught before anything reaches the driver.
struct KernelMismatchError : Error {
  using Error::Error;
};

}  // namespace heatnet
