#pragma once

#include <NimBLEDevice.h>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

#include "sensor_core/phone_link.h"

namespace bionic::firmware {

// The Nordic UART Service on NimBLE-Arduino 2.x: the phone writes request bytes to RX and
// subscribes to notifications on TX. A session starts when the phone subscribes to TX, since
// responses before that would go nowhere; bytes written before then are dropped.
class NusLink : public PhoneLink, NimBLEServerCallbacks, NimBLECharacteristicCallbacks {
 public:
  // Starts NimBLE, the service and advertising (service UUID in the advertisement, the name in
  // the scan response: both do not fit 31 bytes together).
  void Begin(const char* device_name, uint16_t preferred_att_mtu);

  uint32_t ConnectionId() override { return session_id_.load(); }
  uint16_t AttMtu() override { return att_mtu_.load(); }
  size_t Receive(char* buffer, size_t capacity) override;
  bool Notify(const char* data, size_t size) override;

 private:
  // Callbacks; they run on the NimBLE host task, the PhoneLink methods on the loop task.
  void onConnect(NimBLEServer* server, NimBLEConnInfo& info) override;
  void onDisconnect(NimBLEServer* server, NimBLEConnInfo& info, int reason) override;
  void onMTUChange(uint16_t mtu, NimBLEConnInfo& info) override;
  void onWrite(NimBLECharacteristic* characteristic, NimBLEConnInfo& info) override;
  void onSubscribe(NimBLECharacteristic* characteristic, NimBLEConnInfo& info,
                   uint16_t sub_value) override;

  NimBLECharacteristic* tx_ = nullptr;
  std::mutex inbox_mutex_;
  std::string inbox_;
  std::atomic<uint32_t> session_id_{0};
  std::atomic<uint16_t> att_mtu_{23};
  uint32_t sessions_started_ = 0;  // host task only
};

}  // namespace bionic::firmware
