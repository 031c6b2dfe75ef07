#pragma once
// Allocation-free result of a job's Validate()/Run(): null on success, else a
// static message naming the job and the first violated contract.

namespace interpose::motion {

struct JobStatus {
  const char* error = nullptr;  // static storage; never freed

  constexpr bool ok() const { return error == nullptr; }
  constexpr explicit operator bool() const { return ok(); }
  static constexpr JobStatus Ok() { return {}; }
  static constexpr JobStatus Fail(const char* why) { return {why}; }
};

}  // namespace interpose::motion
