// Violation: heap use after initialisation (operator new / delete).
#include <cstdint>

std::uint32_t* makeCounter();
void dropCounter(std::uint32_t* p);
std::uint32_t* makeCounter() { return new std::uint32_t(0U); }
void dropCounter(std::uint32_t* p) { delete p; }
