// Violation: RTTI in flight code (typeid and dynamic_cast).
#include <typeinfo>

struct Base {
  virtual ~Base();
  virtual int id() const;
};
struct Derived : Base {
  int id() const override;
};
Base::~Base() = default;
int Base::id() const { return 0; }
int Derived::id() const { return 1; }

bool isDerived(const Base* b);
bool isDerived(const Base* b) { return dynamic_cast<const Derived*>(b) != nullptr && typeid(*b) == typeid(Derived); }
