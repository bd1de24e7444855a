// Subscribing an object's member function to an LCM channel.
//
// Through lcm::LCM::subscribeFunction and a function of ours, never lcm-cpp's member-function
// subscriptions (subscribe(channel, &Class::method, object)): built by GCC 12 with
// -fsanitize=vptr (the asan preset), their callback reads its subscription from the wrong address
// and calls the method on a null object, so every process and test that received a message
// died under the sanitizers. Reproduced with lcm-cpp's header alone; GCC without the vptr check,
// and clang with it, are clean. The plain-function path has no pointer to a member to get wrong.
#pragma once

#include <lcm/lcm-cpp.hpp>

#include <string>

namespace pronk::lcmio {

// The raw bytes: Method(const lcm::ReceiveBuffer*, const std::string& channel) on owner. For
// untrusted senders, hand them to an LcmInbox (lcm_inbox.hpp).
template <auto Method, class Owner>
lcm::Subscription* subscribeRaw(lcm::LCM& lcm, const std::string& channel, Owner* owner) {
  return lcm.subscribeFunction(
      channel, +[](const lcm::ReceiveBuffer* rb, const std::string& ch, Owner* o) { (o->*Method)(rb, ch); }, owner);
}

// Decoded messages of type Msg, for a trusted peer (tests listening to our own processes):
// Method(const lcm::ReceiveBuffer*, const std::string& channel, const Msg*); one that does not
// decode is skipped.
template <class Msg, auto Method, class Owner>
lcm::Subscription* subscribeDecoded(lcm::LCM& lcm, const std::string& channel, Owner* owner) {
  return lcm.subscribeFunction(
      channel,
      +[](const lcm::ReceiveBuffer* rb, const std::string& ch, Owner* o) {
        Msg m;
        if (m.decode(rb->data, 0, static_cast<int>(rb->data_size)) < 0) return;
        (o->*Method)(rb, ch, &m);
      },
      owner);
}

}  // namespace pronk::lcmio
