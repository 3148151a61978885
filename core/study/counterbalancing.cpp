#include "core/study/counterbalancing.h"

#include <algorithm>
#include <numeric>
#include <random>

namespace scs::study {

std::vector<std::vector<int>> williams_square(int n) {
  if (n <= 0) return {};
  // First row 0, 1, n-1, 2, n-2, ...: its neighbour differences are all distinct mod n,
  // so the cyclic shifts below meet every ordered pair of neighbours once (even n).
  std::vector<int> first = {0};
  for (int j = 1; j < n; ++j) first.push_back(j % 2 == 1 ? (j + 1) / 2 : n - j / 2);
  std::vector<std::vector<int>> rows;
  for (int shift = 0; shift < n; ++shift) {
    std::vector<int> row(first.size());
    std::transform(first.begin(), first.end(), row.begin(), [&](int c) { return (c + shift) % n; });
    rows.push_back(std::move(row));
  }
  if (n % 2 == 1) {
    for (int i = 0; i < n; ++i) {
      rows.emplace_back(rows[static_cast<std::size_t>(i)].rbegin(),
                        rows[static_cast<std::size_t>(i)].rend());
    }
  }
  return rows;
}

int complete_set_size(OrderDesign design, int n) {
  switch (design) {
    case OrderDesign::kLatinSquare:
      return n % 2 == 0 ? n : 2 * n;
    case OrderDesign::kFixed:
      return 1;
    case OrderDesign::kRandom:
      return 1;  // no finite set balances a random order
  }
  return 1;
}

std::vector<int> condition_order(OrderDesign design, int n, int participant_number,
                                 std::uint64_t seed) {
  std::vector<int> order(static_cast<std::size_t>(std::max(n, 0)));
  std::iota(order.begin(), order.end(), 0);
  if (n <= 1) return order;
  const int p = std::max(participant_number, 1) - 1;
  switch (design) {
    case OrderDesign::kLatinSquare: {
      const auto rows = williams_square(n);
      return rows[static_cast<std::size_t>(p) % rows.size()];
    }
    case OrderDesign::kFixed:
      return order;
    case OrderDesign::kRandom: {
      // One generator per participant from (seed, number): SplitMix-style mixing keeps
      // neighbouring numbers' streams unrelated. Fisher-Yates by hand, since
      // std::shuffle's use of the engine is not specified identically everywhere.
      std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(p + 1);
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      std::mt19937_64 rng(z ^ (z >> 31));
      for (std::size_t i = order.size() - 1; i > 0; --i) {
        const std::size_t j = static_cast<std::size_t>(rng() % (i + 1));
        std::swap(order[i], order[j]);
      }
      return order;
    }
  }
  return order;
}

}  // namespace scs::study
