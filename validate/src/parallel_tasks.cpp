#include "parallel_tasks.hpp"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <stdexcept>
#include <thread>

#include "byte_codec.hpp"
#include "pneumo/model/errors.hpp"

namespace pneumo::validate::detail {
std::string What(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "an unknown exception";
  }
}

namespace {

// This process's positions first, first + stride, ...; errors[j] set where task j threw.
void RunLocal(std::size_t count, int threads, std::size_t first, std::size_t stride,
              const std::function<std::string(std::size_t)>& task, std::vector<std::string>* out,
              std::vector<std::exception_ptr>* errors) {
  const std::size_t mine = first < count ? (count - first + stride - 1) / stride : 0;
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t k = next++; k < mine; k = next++) {
      const std::size_t j = first + k * stride;
      try {
        (*out)[j] = task(j);
      } catch (...) {
        (*errors)[j] = std::current_exception();
      }
    }
  };
  const auto n = static_cast<std::size_t>(std::max(1, threads));
  if (std::min(n, mine) <= 1) return worker();
  std::vector<std::thread> pool;
  for (std::size_t t = 0; t < std::min(n, mine); ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
}

}  // namespace

std::vector<std::string> RunTasks(std::size_t count, int threads, const Distribution* distribution,
                                  const std::function<std::string(std::size_t)>& task) {
  std::vector<std::string> out(count);
  std::vector<std::exception_ptr> errors(count);
  const bool alone = distribution == nullptr || distribution->size() <= 1;
  const auto rank = alone ? std::size_t{0} : static_cast<std::size_t>(distribution->rank());
  const auto size = alone ? std::size_t{1} : static_cast<std::size_t>(distribution->size());
  RunLocal(count, threads, rank, size, task, &out, &errors);
  const auto first_error = std::find_if(errors.begin(), errors.end(), [](auto& e) { return e != nullptr; });
  if (alone) {
    if (first_error != errors.end()) std::rethrow_exception(*first_error);
    return out;
  }
  // Each process sends its tasks' bytes, or its lowest failing position and what it threw.
  std::string mine;
  if (first_error != errors.end()) {
    Put<std::uint8_t>(&mine, 0);
    Put<std::uint64_t>(&mine, static_cast<std::uint64_t>(first_error - errors.begin()));
    PutText(&mine, What(*first_error));
  } else {
    Put<std::uint8_t>(&mine, 1);
    for (std::size_t j = rank; j < count; j += size) PutText(&mine, out[j]);
  }
  const std::vector<std::string> all = distribution->AllGather(mine);
  PNEUMO_CHECK(all.size() == size);
  std::size_t failed_at = count;
  std::string failure;
  for (std::size_t r = 0; r < size; ++r) {
    Reader in(all[r]);
    if (in.Get<std::uint8_t>() == 1) {
      if (r != rank)
        for (std::size_t j = r; j < count; j += size) out[j] = in.Text();
      continue;
    }
    const std::size_t j = in.Count();
    const std::string what = in.Text();
    if (j < failed_at) {
      failed_at = j;
      failure = r == rank ? what : what + " (on process " + std::to_string(r) + ")";
    }
  }
  if (failed_at < count) {
    if (first_error != errors.end() && static_cast<std::size_t>(first_error - errors.begin()) == failed_at)
      std::rethrow_exception(*first_error);
    throw std::runtime_error(failure);
  }
  return out;
}

}  // namespace pneumo::validate::detail
