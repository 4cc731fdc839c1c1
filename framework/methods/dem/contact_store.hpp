// The DEM's contact state, kept beside the lists that find the contacts (the idea of LAMMPS's
// fix neigh/history): one entry per listed pair of the half neighbour list, one per particle and
// wall it may touch, and one per bonded pair that has left the list. A law's state (a shear spring,
// a bond's forces) lives in the entry of its pair, so a step finds it by position, not by search,
// and no capacity per particle limits how many contacts a particle has.
//
// Across a rebuild of a list the state travels as records keyed by the particles' persistent ids
// (ContactRecords): taken out of the old entries, then put into the new entry of the same pair. A
// bonded pair whose particles moved apart beyond the list stays as a far entry until its law breaks
// the bond. Checkpoints hold the records, so a resumed run does not depend on the list's order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace cf::dem_method {

// One per-contact state array of a law.
struct StateField {
  std::string name;  // plugin.field
  int comps = 1;     // per contact
  bool odd = false;  // a vector or angular quantity of i relative to j: negated when i and j swap
};

inline constexpr std::uint8_t kActive = 1;  // the entry is a contact: its state is the law's history
inline constexpr std::uint8_t kBonded = 2;  // the contact carries a bond

// The flags and state of the entries of one list. An entry that is not active has no state: its
// arrays are zeroed when it becomes a contact (activate), so a separation clears the history.
class ContactTable {
 public:
  void layout(const std::vector<StateField>& fields);
  // `entries` entries, none active.
  void reset(std::size_t entries);
  std::size_t size() const { return flags.size(); }
  void activate(std::size_t e, std::uint8_t flag_bits) {
    flags[e] = flag_bits;
    for (std::size_t f = 0; f < state.size(); ++f)
      for (int c = 0; c < comps_[f]; ++c) state[f][e * comps_[f] + c] = 0;
  }
  std::size_t count(std::uint8_t bits) const;  // entries with all of `bits`
  std::size_t bytes() const;

  std::vector<std::uint8_t> flags;
  std::vector<std::vector<double>> state;  // per field, comps per entry

 private:
  std::vector<int> comps_;
};

inline constexpr std::int64_t wall_code(int w) { return -2 - w; }  // a record's partner code for wall w

// Contacts independent of the particle order and of the lists: owner id, partner code (a particle
// id, or wall_code(w)), flags and state, in buckets by owner id.
class ContactRecords {
 public:
  explicit ContactRecords(const std::vector<StateField>& fields);
  void add(std::int64_t owner, std::int64_t partner, const ContactTable& t, std::size_t e);
  void append(const ContactRecords& more);  // its records after these, in its order
  // Buckets the records by owner (ids below `ids`); call after the adds, before take().
  void index(std::size_t ids);
  // Puts the record owner → partner into entry e of t, or with both_ways the record partner → owner
  // with its odd fields negated (the pair seen from the other side); marks it used. False: none.
  // Concurrent calls are safe for distinct pairs.
  bool take(std::int64_t owner, std::int64_t partner, bool both_ways, ContactTable& t, std::size_t e);
  std::size_t size() const { return owner_.size(); }
  std::int64_t owner(std::size_t k) const { return owner_[k]; }
  std::int64_t partner(std::size_t k) const { return partner_[k]; }
  std::uint8_t flags(std::size_t k) const { return flags_[k]; }
  bool used(std::size_t k) const { return used_[k] != 0; }
  // Record k into entry e of t.
  void put(std::size_t k, ContactTable& t, std::size_t e, bool swap) const;

  // The records as named arrays (contacts.owner, contacts.partner: int64; contacts.flags: uint8;
  // contacts.<field>: double), for checkpoints; from_arrays checks their shapes.
  std::map<std::string, std::string> arrays() const;
  static ContactRecords from_arrays(const std::vector<StateField>& fields, const std::map<std::string, std::string>& arrays);

 private:
  std::ptrdiff_t find(std::int64_t owner, std::int64_t partner) const;

  const std::vector<StateField>* fields_;
  std::vector<std::int64_t> owner_, partner_;
  std::vector<std::uint8_t> flags_, used_;
  std::vector<std::vector<double>> state_;
  std::vector<std::uint32_t> start_, order_;  // CSR by owner id into the records
};

}  // namespace cf::dem_method
