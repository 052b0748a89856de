#pragma once
// An append-only array whose storage never moves while it grows: the columns of a History, and a
// session's samples (SampleLog), whose first n elements another thread may read while it grows. A std::vector doubles by copying, and for a live session every column of a
// History crosses a power of two in the same append (524,288 samples at 42 min, 1,048,576 at 84 min);
// the copies left ~55 MB of freed heap that malloc kept (measured, docs/gui.md). Here the array
// reserves address space for kMaxElements once (mmap, MAP_NORESERVE: no memory is committed) and
// the kernel backs pages as they are first written, so growth costs no copy and no transient
// memory; clear() hands the pages back (madvise). Where the reservation is refused (e.g. ulimit -v,
// strict overcommit) it falls back to heap storage that grows by copying. Header only, Linux/POSIX.

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstddef>
#include <memory>
#include <type_traits>

namespace sd::ui {

// T must be trivially destructible (clear() drops elements without destructors). ImuSample qualifies
// but is not trivially copyable (Eigen members), so elements are copy-constructed, never memcpy'd.
template <typename T>
class StableArray {
  static_assert(std::is_trivially_destructible_v<T> && std::is_copy_constructible_v<T>);

 public:
  // 2^26 samples: 3.7 days at 207 Hz (256 MiB of address space for a float column).
  static constexpr std::size_t kMaxElements = std::size_t{1} << 26;

  StableArray() = default;
  StableArray(const StableArray& o) { *this = o; }
  StableArray& operator=(const StableArray& o) {
    if (this == &o) return *this;
    clear();
    reserve(o.size_);
    std::uninitialized_copy_n(o.data_, o.size_, data_);
    size_ = o.size_;
    return *this;
  }
  StableArray(StableArray&& o) noexcept { swap(o); }
  StableArray& operator=(StableArray&& o) noexcept {
    swap(o);
    return *this;
  }
  ~StableArray() { release(); }

  void push_back(const T& v) {
    if (size_ == capacity_) grow(size_ + 1);
    std::construct_at(data_ + size_, v);
    ++size_;
  }
  void append(const T* first, std::size_t n) {
    if (size_ + n > capacity_) grow(size_ + n);
    std::uninitialized_copy_n(first, n, data_ + size_);
    size_ += n;
  }
  void reserve(std::size_t n) {
    if (n > capacity_) grow(n);
  }
  // Empties the array; mapped pages go back to the system (the reservation stays).
  void clear() {
    if (mapped_ && size_ > 0) madvise(data_, roundUp(size_ * sizeof(T)), MADV_DONTNEED);
    size_ = 0;
  }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const T* data() const { return data_; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  const T& front() const { return data_[0]; }
  const T& back() const { return data_[size_ - 1]; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }
  // Memory held: the pages written so far when mapped, else the heap capacity.
  std::size_t bytes() const { return mapped_ ? roundUp(size_ * sizeof(T)) : capacity_ * sizeof(T); }
  bool mapped() const { return mapped_; }

 private:
  static std::size_t roundUp(std::size_t b) {
    const auto page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
    return (b + page - 1) / page * page;
  }
  void grow(std::size_t n) {
    if (!data_ && n <= kMaxElements) {
      void* p = mmap(nullptr, kMaxElements * sizeof(T), PROT_READ | PROT_WRITE,
                     MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
      if (p != MAP_FAILED) {
        data_ = static_cast<T*>(p);
        capacity_ = kMaxElements;
        mapped_ = true;
        return;
      }
    }
    // Heap: geometric growth by copying (also past kMaxElements of a mapping).
    const std::size_t cap = std::max({n, 2 * capacity_, std::size_t{1024}});
    auto* fresh = static_cast<T*>(::operator new(cap * sizeof(T)));
    std::uninitialized_copy_n(data_, size_, fresh);
    release();
    data_ = fresh;
    capacity_ = cap;
  }
  void release() {
    if (!data_) return;
    if (mapped_) munmap(data_, kMaxElements * sizeof(T));
    else ::operator delete(data_);
    data_ = nullptr;
    capacity_ = 0;
    mapped_ = false;
  }
  void swap(StableArray& o) noexcept {
    std::swap(data_, o.data_);
    std::swap(size_, o.size_);
    std::swap(capacity_, o.capacity_);
    std::swap(mapped_, o.mapped_);
  }

  T* data_ = nullptr;
  std::size_t size_ = 0, capacity_ = 0;
  bool mapped_ = false;
};

}  // namespace sd::ui
